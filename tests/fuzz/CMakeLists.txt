# The scene loader under fuzzing. One entry point (scene_fuzz.cpp), two drivers:
# - scene_fuzz: libFuzzer with ASan + UBSan, built with clang when LIGHTLAB_FUZZ=ON. In a clang
#   build it is a target here; in a GCC build a nested clang build of this tree (build/tests/
#   fuzz/clang) makes it, so that `-DLIGHTLAB_FUZZ=ON` works whatever the main compiler.
# - scene_fuzz_replay: the same entry point over the saved corpus, in every test build (CTest
#   fuzz_corpus_replay). Where clang with libFuzzer is there, CTest fuzz_scene_short also runs
#   the fuzzer for a short while.
set(fuzz_seeds ${PROJECT_SOURCE_DIR}/app/scenes ${PROJECT_SOURCE_DIR}/tests/scenes/bad
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/crashes)
set(fuzz_short_seconds 30 CACHE STRING "Seconds of the CTest fuzz_scene_short run")

if(LIGHTLAB_TESTS)
  add_executable(scene_fuzz_replay scene_fuzz.cpp replay_main.cpp)
  target_link_libraries(scene_fuzz_replay PRIVATE lightlab_scene)
  add_test(NAME fuzz_corpus_replay COMMAND scene_fuzz_replay ${fuzz_seeds})
endif()

# The libFuzzer flags; the fuzzer compiles lightlab_scene's own sources with them (coverage
# instrumentation), so the library every other target links stays as it is.
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
string(REPLACE ";" "|" fuzz_seeds_arg "${fuzz_seeds}")
set(fuzz_run_args -DSECONDS=${fuzz_short_seconds} -DSEEDS=${fuzz_seeds_arg}
    -DDICT=${CMAKE_CURRENT_SOURCE_DIR}/scene.dict -DWORK=${CMAKE_CURRENT_BINARY_DIR}/short-run)

if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  if(LIGHTLAB_FUZZ)
    get_target_property(scene_sources lightlab_scene SOURCES)
    get_target_property(scene_dir lightlab_scene SOURCE_DIR)
    set(fuzz_sources scene_fuzz.cpp)
    foreach(src IN LISTS scene_sources)
      cmake_path(ABSOLUTE_PATH src BASE_DIRECTORY ${scene_dir})
      list(APPEND fuzz_sources ${src})
    endforeach()
    add_executable(scene_fuzz ${fuzz_sources})
    target_include_directories(scene_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/lib)
    target_link_libraries(scene_fuzz PRIVATE glm::glm tomlplusplus::tomlplusplus)
    target_compile_options(scene_fuzz PRIVATE ${fuzz_flags})
    target_link_options(scene_fuzz PRIVATE ${fuzz_flags})
    add_test(NAME fuzz_scene_short COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:scene_fuzz>
             ${fuzz_run_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/short_run.cmake)
    set_tests_properties(fuzz_scene_short PROPERTIES TIMEOUT 600)
  endif()
  return()
endif()

# Not clang: find one that has libFuzzer's runtime (Debian: clang + libclang-rt-14-dev).
find_program(LIGHTLAB_CLANGXX NAMES clang++ clang++-14)
find_program(LIGHTLAB_CLANG NAMES clang clang-14)
if(LIGHTLAB_CLANGXX AND LIGHTLAB_CLANG AND NOT DEFINED LIGHTLAB_CLANG_HAS_LIBFUZZER)
  set(probe ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer_probe.cpp)
  file(WRITE ${probe} "#include <cstddef>\n#include <cstdint>\nextern \"C\" int "
       "LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
  execute_process(COMMAND ${LIGHTLAB_CLANGXX} -fsanitize=fuzzer,address,undefined ${probe}
                  -o ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer_probe
                  RESULT_VARIABLE probe_result OUTPUT_QUIET ERROR_QUIET)
  if(probe_result EQUAL 0)
    set(has ON)
  else()
    set(has OFF)
  endif()
  set(LIGHTLAB_CLANG_HAS_LIBFUZZER ${has} CACHE BOOL "clang can link libFuzzer + ASan + UBSan")
endif()
if(NOT LIGHTLAB_CLANG_HAS_LIBFUZZER)
  if(LIGHTLAB_FUZZ)
    message(FATAL_ERROR "LIGHTLAB_FUZZ=ON needs clang with libFuzzer (Debian: clang "
                        "libclang-rt-14-dev; ./setup.sh --tests installs them)")
  endif()
  message(STATUS "clang with libFuzzer not found: CTest fuzz_scene_short left out")
  return()
endif()

set(nested_dir ${CMAKE_CURRENT_BINARY_DIR}/clang)
set(nested_args -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${nested_dir}
    -DCC=${LIGHTLAB_CLANG} -DCXX=${LIGHTLAB_CLANGXX} -DGENERATOR=${CMAKE_GENERATOR})
if(LIGHTLAB_FUZZ)
  # The nested build as a target of this one: build/tests/fuzz/clang/tests/fuzz/scene_fuzz.
  add_custom_target(scene_fuzz ALL
    COMMAND ${CMAKE_COMMAND} ${nested_args} -DBUILD_ONLY=ON
            -P ${CMAKE_CURRENT_SOURCE_DIR}/short_run.cmake
    COMMENT "Building scene_fuzz with clang in ${nested_dir}" USES_TERMINAL)
endif()
if(LIGHTLAB_TESTS)
  add_test(NAME fuzz_scene_short COMMAND ${CMAKE_COMMAND} ${nested_args} ${fuzz_run_args}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/short_run.cmake)
  # The first run builds the fuzzer (a minute or two on 2 cores), then fuzzes.
  set_tests_properties(fuzz_scene_short PROPERTIES TIMEOUT 900)
endif()
