# CTest tests that run the built lightlab binary (cli_*.sh, bash), with a fault-injection
# library for OSMesa (fault_shim.c, LD_PRELOAD), and C++ drivers for what needs one process:
# memory over a thousand renders, determinism in one process.
add_library(lightlab_fault_shim MODULE fault_shim.c)
target_link_libraries(lightlab_fault_shim PRIVATE ${CMAKE_DL_LIBS})

if(LIGHTLAB_SANITIZE)
  set(sanitized 1)
else()
  set(sanitized 0)
endif()
file(GLOB cli_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
list(REMOVE_ITEM cli_scripts ${CMAKE_CURRENT_SOURCE_DIR}/cli_lib.sh)
foreach(script IN LISTS cli_scripts)
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "LIGHTLAB=$<TARGET_FILE:lightlab>;FAULT_SHIM=$<TARGET_FILE:lightlab_fault_shim>;WORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name};SOURCE_DIR=${PROJECT_SOURCE_DIR};SANITIZED=${sanitized}"
    SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS cli)
endforeach()

# One executable per <thing>_test.cpp (GoogleTest), linked against the libraries.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src IN LISTS cli_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lightlab_gl lightlab_scene lightlab_image
    lightlab_reference GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LIGHTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "GALLIUM_DRIVER=llvmpipe" TIMEOUT 900 LABELS cli)
endforeach()
