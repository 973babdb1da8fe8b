# GL against the reference and against hand-computed values; one executable per test file.
file(GLOB gl_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER gl_tests EXCLUDE REGEX "/gl_link_order_test\\.cpp$")  # linked specially, below
foreach(src IN LISTS gl_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lightlab_gl lightlab_scene lightlab_image
    lightlab_reference lightlab_compare GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    LIGHTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LIGHTLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endforeach()

# The levels and EGL on the second genuine GL too. OSMesa and EGL read GALLIUM_DRIVER once per
# process (per display), so softpipe is a second run of the same executables.
foreach(name gl_feedback_test gl_probe_test gl_egl_test)
  gtest_discover_tests(${name} TEST_PREFIX "softpipe." DISCOVERY_TIMEOUT 120
    PROPERTIES ENVIRONMENT GALLIUM_DRIVER=softpipe)
endforeach()

# libGL (GLVND) linked before libOSMesa: every direct gl* call of this executable goes to
# libGL, and lightlab's OSMesa rendering must not care (it calls through OSMesaGetProcAddress).
add_executable(gl_link_order_test gl_link_order_test.cpp)
target_link_libraries(gl_link_order_test PRIVATE PkgConfig::GLlib lightlab_gl lightlab_scene
  lightlab_image GTest::gtest_main ${CMAKE_DL_LIBS})
target_compile_definitions(gl_link_order_test PRIVATE LIGHTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(gl_link_order_test DISCOVERY_TIMEOUT 120)
