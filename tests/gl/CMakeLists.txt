# GL against the reference and against hand-computed values; one executable per test file.
file(GLOB gl_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src IN LISTS gl_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lightlab_gl lightlab_scene lightlab_image
    lightlab_reference lightlab_compare GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    LIGHTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LIGHTLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endforeach()
