# One executable per <thing>_test.cpp, discovered by CTest.
file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src IN LISTS unit_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lightlab_scene lightlab_image lightlab_reference
    lightlab_compare GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    LIGHTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LIGHTLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Named FILE.Suite.Test, so that ctest -R can select by file as well as by suite.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${name}.")
endforeach()
# png_test reads lightlab's PNGs back with OpenImageIO itself: an independent reader.
target_link_libraries(png_test PRIVATE PkgConfig::OpenImageIO)
# The verification library (and through it GL) only where a test needs it.
target_link_libraries(stability_cases_test PRIVATE lightlab_verify lightlab_gl)
target_link_libraries(study_test PRIVATE lightlab_verify lightlab_gl)
target_link_libraries(stability_report_test PRIVATE lightlab_verify lightlab_gl)
