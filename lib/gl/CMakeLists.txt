# The only target that sees GL headers. libGL is not linked here: entry points come from the
# backend (OSMesaGetProcAddress / eglGetProcAddress), see api.h.
add_library(lightlab_gl
  api.cpp
  call_trace.cpp
  driver.cpp
  osmesa_backend.cpp)
target_include_directories(lightlab_gl PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_gl PUBLIC lightlab_scene lightlab_image PRIVATE PkgConfig::OSMesa)

if(LIGHTLAB_WINDOW)
  add_subdirectory(window)
endif()
