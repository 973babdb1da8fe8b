# cmake -P script: builds scene_fuzz in a nested clang build if asked (BUILD_DIR …), then runs
# it for SECONDS over a scratch corpus seeded with SEEDS ("|"-separated directories). Fails on
# any crash, hang (60 s for one input: one takes well under a second even under ASan, the
# rest is a loaded machine), leak or sanitizer report.
#   -DFUZZER=path                        an existing fuzzer, or
#   -DSOURCE_DIR -DBUILD_DIR -DCC -DCXX -DGENERATOR   the nested build that makes it
#   -DBUILD_ONLY=ON                      only build
#   -DSECONDS -DSEEDS -DDICT -DWORK      the run
if(NOT FUZZER)
  if(NOT EXISTS ${BUILD_DIR}/CMakeCache.txt)
    execute_process(
      COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${BUILD_DIR} -G ${GENERATOR}
              -DCMAKE_C_COMPILER=${CC} -DCMAKE_CXX_COMPILER=${CXX}
              -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIGHTLAB_FUZZ=ON -DLIGHTLAB_TESTS=OFF
              -DLIGHTLAB_SANITIZE=OFF -DLIGHTLAB_WINDOW=OFF
      RESULT_VARIABLE rc OUTPUT_QUIET)
    if(NOT rc EQUAL 0)
      file(REMOVE ${BUILD_DIR}/CMakeCache.txt)
      message(FATAL_ERROR "configuring the clang fuzz build in ${BUILD_DIR} failed")
    endif()
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target scene_fuzz
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building scene_fuzz in ${BUILD_DIR} failed")
  endif()
  set(FUZZER ${BUILD_DIR}/tests/fuzz/scene_fuzz)
endif()
if(BUILD_ONLY)
  return()
endif()

# libFuzzer adds what it finds to the first corpus directory: a scratch one, never the sources.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
string(REPLACE "|" ";" seeds "${SEEDS}")
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=60 -rss_limit_mb=2048 -max_len=8192
          -dict=${DICT} -print_final_stats=1 -artifact_prefix=${WORK}/artifacts/
          ${WORK}/corpus ${seeds}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scene_fuzz found a problem (exit ${rc}); the input is in "
                      "${WORK}/artifacts: save it under tests/fuzz/crashes/")
endif()
