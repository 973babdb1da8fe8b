# The CPU pipeline. Depends on scene and image only, never on GL.
file(GLOB reference_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(reference_sources)
  add_library(lightlab_reference STATIC ${reference_sources})
  target_include_directories(lightlab_reference PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(lightlab_reference PUBLIC lightlab_scene lightlab_image Threads::Threads quadmath)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # clang ships no quadmath.h (__float128's functions): GCC's serves it. Only that header (and
    # the one it includes) is copied into the build, so that GCC's intrinsic headers, which sit
    # beside it, cannot shadow clang's own.
    file(GLOB quadmath_headers /usr/lib/gcc/${CMAKE_LIBRARY_ARCHITECTURE}/*/include/quadmath.h)
    if(NOT quadmath_headers)
      message(FATAL_ERROR "quadmath.h not found under /usr/lib/gcc (Debian: libgcc-12-dev)")
    endif()
    list(GET quadmath_headers -1 quadmath_header)
    get_filename_component(quadmath_dir ${quadmath_header} DIRECTORY)
    file(COPY ${quadmath_dir}/quadmath.h ${quadmath_dir}/quadmath_weak.h
         DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/quadmath-include)
    target_include_directories(lightlab_reference SYSTEM PUBLIC
                               ${CMAKE_CURRENT_BINARY_DIR}/quadmath-include)
  endif()
else()
  add_library(lightlab_reference INTERFACE)
  target_include_directories(lightlab_reference INTERFACE ${PROJECT_SOURCE_DIR})
  target_link_libraries(lightlab_reference INTERFACE lightlab_scene lightlab_image)
endif()
