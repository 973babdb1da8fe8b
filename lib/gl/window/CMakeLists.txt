# The interactive window (GLFW + Dear ImGui's GLFW/OpenGL2 backends), owned by the window work.
#
# lightlab_window_model: what the window edits and shows, without any GL or GLFW (the scene
# editor, undo/redo, presets, TOML export, the listing diff): unit-testable without a display.
add_library(lightlab_window_model
  scene_editor.cpp
  material_presets.cpp
  scene_toml.cpp
  listing_diff.cpp)
target_include_directories(lightlab_window_model PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(lightlab_window_model PUBLIC lightlab_scene)

# lightlab_window: GL in a GLFW context and the ImGui application. Dear ImGui's OpenGL2
# backend and GLFW call gl* directly, so libGL (GLVND) is linked PUBLIC here and must come
# before libOSMesa on the final link line (DESIGN.md); lightlab's own GL code goes through
# gl::Api, filled by glfwGetProcAddress.
add_library(lightlab_window
  window_gl.cpp
  scene_context.cpp
  workers.cpp
  window_app.cpp)
target_include_directories(lightlab_window PUBLIC ${PROJECT_SOURCE_DIR}/lib)
# Order matters: libimgui.a before libGL (it needs gl*), libGL before libOSMesa (lightlab_gl's).
target_link_libraries(lightlab_window
  PUBLIC PkgConfig::ImGui PkgConfig::GLlib glfw lightlab_window_model lightlab_gl
         lightlab_scene lightlab_image lightlab_reference lightlab_compare Threads::Threads)
target_compile_definitions(lightlab_window PUBLIC LIGHTLAB_HAS_WINDOW=1)
