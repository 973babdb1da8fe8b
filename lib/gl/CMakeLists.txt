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

# lightlab_gl_window: genuine GL in a GLFW window's context: the scene's (SceneContext, every
# frame from GL's initial state) and the UI's (UiContext: clears, textures, read-back). Entry
# points come from glfwGetProcAddress into gl::Api and WindowApi; libGL is not linked here (the
# window application, app/window, links it for Dear ImGui). Nothing here knows the reference.
if(LIGHTLAB_WINDOW)
  add_library(lightlab_gl_window
    window_gl.cpp
    scene_context.cpp
    ui_context.cpp)
  target_include_directories(lightlab_gl_window PUBLIC ${PROJECT_SOURCE_DIR}/lib)
  target_link_libraries(lightlab_gl_window PUBLIC lightlab_gl lightlab_scene lightlab_image glfw)
endif()
