# lightlab_window: the interactive window, `lightlab window` (GLFW, Dear ImGui with its GLFW
# and OpenGL2 backends): the UI, the threads rendering behind it (genuine GL in its own GLFW
# context, the reference, the diff), the listing diff. It edits scenes with lightlab_scene_edit
# and draws GL through lightlab_gl_window (lib/gl: the GLFW contexts); no GL header here.
# app/cmd_window.cpp calls it through window_app.h alone.
#
# Dear ImGui's OpenGL2 backend and GLFW call gl* directly, so libGL (GLVND) is linked PUBLIC
# here and must come before libOSMesa on the final link line: a direct gl* call goes to
# whichever of the two the linker put first, and OSMesa then renders nothing
# (tests/gl/gl_link_order_test.cpp). lightlab's own GL code goes through gl::Api.
add_library(lightlab_window STATIC
  window_app.cpp
  workers.cpp
  listing_diff.cpp
  listing_model.cpp)
target_include_directories(lightlab_window PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# Order matters: libimgui.a before libGL (it needs gl*), libGL before libOSMesa (lightlab_gl's).
target_link_libraries(lightlab_window
  PUBLIC PkgConfig::ImGui PkgConfig::GLlib glfw lightlab_gl_window lightlab_scene_edit
         lightlab_gl lightlab_scene lightlab_image lightlab_reference lightlab_compare
         Threads::Threads)
target_compile_definitions(lightlab_window PUBLIC LIGHTLAB_HAS_WINDOW=1)
