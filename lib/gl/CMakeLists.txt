# The only target that sees GL headers. libGL is not linked here: entry points come from the
# backend (OSMesaGetProcAddress / eglGetProcAddress), see api.h. libEGL (GLVND) exports only
# egl* symbols (measured: nm -D), so linking it sends no gl* call anywhere.
add_library(lightlab_gl
  api.cpp
  backend.cpp
  call_trace.cpp
  driver.cpp
  egl_backend.cpp
  levels.cpp
  osmesa_backend.cpp)
target_include_directories(lightlab_gl PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_gl PUBLIC lightlab_scene lightlab_image
  PRIVATE PkgConfig::OSMesa PkgConfig::EGL)

if(LIGHTLAB_WINDOW)
  add_subdirectory(window)
endif()
