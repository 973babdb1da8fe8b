# The window: the application (app/window), its GL (lib/gl: scene_context, ui_context) and
# what it edits with (lib/scene: edit, presets, write). The editor's test needs neither GL nor
# the window and is built without it too; listing_diff_test needs no display; the GL ones run
# under `xvfb-run -a` (a private X server each), skipped with a message when xvfb-run is
# missing.
get_filename_component(lightlab_root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
add_executable(scene_editor_test scene_editor_test.cpp)
target_link_libraries(scene_editor_test PRIVATE lightlab_scene_edit lightlab_scene
  GTest::gtest_main)
target_compile_definitions(scene_editor_test PRIVATE LIGHTLAB_SOURCE_DIR="${lightlab_root}")
gtest_discover_tests(scene_editor_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "window")

if(NOT TARGET lightlab_window)
  return()
endif()

add_executable(listing_diff_test listing_diff_test.cpp)
target_link_libraries(listing_diff_test PRIVATE lightlab_window GTest::gtest_main)
gtest_discover_tests(listing_diff_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "window")
# The listing's draggable literals and camera notes (OSMesa: no display).
add_executable(listing_model_test listing_model_test.cpp)
target_link_libraries(listing_model_test PRIVATE lightlab_window GTest::gtest_main)
target_compile_definitions(listing_model_test PRIVATE LIGHTLAB_SOURCE_DIR="${lightlab_root}")
gtest_discover_tests(listing_model_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "window")

find_program(XVFB_RUN xvfb-run)
if(NOT XVFB_RUN)
  message(STATUS "xvfb-run not found: the window's GL tests are not registered (setup.sh --tests)")
  return()
endif()

# One CTest entry per executable: each runs whole under its own X server. -noreset: these
# executables initialize and terminate GLFW once per test, and Xvfb by default resets when its
# last client disconnects — a test starting during the reset found no display ("X11: Failed to
# open display :100", window_pixels_test, 1 run in 2 of the whole suite at -j2). The screen is
# xvfb-run's default.
foreach(name window_pixels_test window_edit_test window_resize_test window_reload_test
             window_layout_test)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE lightlab_window GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LIGHTLAB_SOURCE_DIR="${lightlab_root}")
  add_test(NAME window.${name}
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24 -noreset" $<TARGET_FILE:${name}>)
  set_tests_properties(window.${name} PROPERTIES TIMEOUT 300 LABELS "window")
endforeach()

# The command line: no display (exit 3, naming xvfb-run and lightlab render); the scripted
# --no-ui screenshot against `lightlab render` (idiff: identical pixels).
add_test(NAME window.cli.no_display
  COMMAND ${CMAKE_COMMAND} -DLIGHTLAB=$<TARGET_FILE:lightlab>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/no_display.cmake)
set_tests_properties(window.cli.no_display PROPERTIES LABELS "window")
find_program(IDIFF idiff)
if(IDIFF)
  foreach(scene shading-flat shading-gouraud two-sided)
    add_test(NAME window.cli.screenshot.${scene}
      COMMAND ${CMAKE_COMMAND} -DLIGHTLAB=$<TARGET_FILE:lightlab> -DXVFB_RUN=${XVFB_RUN}
              -DIDIFF=${IDIFF} -DSCENE=${scene} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli-${scene}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/screenshot.cmake)
    set_tests_properties(window.cli.screenshot.${scene} PROPERTIES TIMEOUT 120 LABELS "window")
  endforeach()
endif()

# Export: the TOML loads and renders the same picture; the C program is `lightlab trace`'s.
add_test(NAME window.cli.export
  COMMAND ${CMAKE_COMMAND} -DLIGHTLAB=$<TARGET_FILE:lightlab> -DXVFB_RUN=${XVFB_RUN}
          -DIDIFF=${IDIFF} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli-export
          -P ${CMAKE_CURRENT_SOURCE_DIR}/export.cmake)
set_tests_properties(window.cli.export PROPERTIES TIMEOUT 120 LABELS "window")

# Frame times with the UI at 1280×720 under Xvfb (llvmpipe): logged (ctest -V, and the CSV
# files), not asserted — only that the session ran without a GL error.
foreach(scene intro-terms material-presets watt-kd-ks)
  foreach(mode idle drag)
    set(extra "")
    if(mode STREQUAL "drag")
      set(extra "--drag")
    endif()
    add_test(NAME window.timing.${scene}.${mode}
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:lightlab> window ${scene}
              --size 1280x720 --frames 600 --stats ${extra}
              --timing ${CMAKE_CURRENT_BINARY_DIR}/timing-${scene}-${mode}.csv)
    set_tests_properties(window.timing.${scene}.${mode} PROPERTIES TIMEOUT 300
      LABELS "window;timing" PASS_REGULAR_EXPRESSION "\"gl_errors\":\\[\\]")
  endforeach()
endforeach()

if(LIGHTLAB_SANITIZE)
  # Mesa's GLX dlopens its DRI driver and unloads it at exit: blocks only that library's
  # globals still pointed to then look leaked to LeakSanitizer, from an "<unknown module>" that
  # no suppression can name (measured: 56–168-byte blocks in every window test). Preloaded, the
  # driver stays mapped to the end and those blocks stay reachable; nothing is suppressed, so
  # lightlab's own allocations stay fully checked.
  find_file(LIGHTLAB_DRI_SWRAST swrast_dri.so
            PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri /usr/lib/dri NO_DEFAULT_PATH)
  if(LIGHTLAB_DRI_SWRAST)
    get_property(window_tests DIRECTORY PROPERTY TESTS)
    set_property(TEST ${window_tests} APPEND PROPERTY ENVIRONMENT_MODIFICATION
                 "LD_PRELOAD=set:${LIGHTLAB_DRI_SWRAST}"
                 "ASAN_OPTIONS=string_append::verify_asan_link_order=0")
  endif()
endif()
