# unit/ and gl/: GoogleTest. cli/: the built lightlab binary (exit codes, messages, atomic
# outputs, environment faults, GL errors, determinism, memory). browser/: HTML reports in
# headless Chromium. fuzz/: the scene loader's libFuzzer target and its corpus replay.
if(LIGHTLAB_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(unit)
  add_subdirectory(gl)
  add_subdirectory(conformance)  # the lightlab command: info, render, gallery, conform
  add_subdirectory(window)
  add_subdirectory(cli)
  add_subdirectory(browser)
endif()
add_subdirectory(fuzz)
if(LIGHTLAB_BENCH)
  add_subdirectory(bench)
endif()

if(LIGHTLAB_SANITIZE)
  # Every test of this build runs with these options: ctest reads this file before it starts
  # the tests, and the tests inherit its environment. Leaks inside Mesa and LLVM are
  # suppressed by library name only (lsan.supp); lightlab's own code stays fully checked.
  # Options already in the environment come last, so they win.
  set(sanitizer_env ${CMAKE_CURRENT_BINARY_DIR}/sanitizer_env.cmake)
  file(WRITE ${sanitizer_env} "\
set(ENV{ASAN_OPTIONS} \"detect_leaks=1:strict_string_checks=1:check_initialization_order=1:\
detect_stack_use_after_return=1:\$ENV{ASAN_OPTIONS}\")
set(ENV{LSAN_OPTIONS} \"suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0:\
\$ENV{LSAN_OPTIONS}\")
set(ENV{UBSAN_OPTIONS} \"print_stacktrace=1:halt_on_error=1:\$ENV{UBSAN_OPTIONS}\")
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${sanitizer_env})
endif()
