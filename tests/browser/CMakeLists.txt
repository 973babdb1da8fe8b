# HTML reports in a real browser: html_check opens any HTML files in headless Chromium and fails
# on an image that does not load, a console error, an uncaught exception, a failed request or
# a broken local link; it keeps a full-page screenshot of each page as the test's artefact
# (build/tests/browser/artefacts/).
add_executable(html_check html_check.cpp)
target_link_libraries(html_check PRIVATE nlohmann_json::nlohmann_json)

find_program(LIGHTLAB_CHROMIUM NAMES chromium chromium-browser)
if(NOT LIGHTLAB_CHROMIUM)
  set(LIGHTLAB_CHROMIUM /usr/bin/chromium)  # absent: the tests report themselves skipped
endif()
set(artefacts ${CMAKE_CURRENT_BINARY_DIR}/artefacts)

# The checker can fail: every fault of fixtures/broken.html is found; fixtures/clean.html passes.
add_test(NAME browser_detects_faults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/detects_faults.sh $<TARGET_FILE:html_check>
                 ${LIGHTLAB_CHROMIUM} ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
set_tests_properties(browser_detects_faults PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                     LABELS browser)

# browser_pages(NAME OUT PAGES page… COMMAND command…): COMMAND writes HTML into OUT (test
# browser_NAME_render; exit 0 or 1, a comparison that fails still writes its report), then
# html_check opens each page (test browser_NAME).
function(browser_pages name out)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "PAGES;COMMAND")
  list(TRANSFORM arg_PAGES PREPEND ${out}/)
  add_test(NAME browser_${name}_render
           COMMAND bash -c "rm -rf \"$1\" && shift && \"$@\"; rc=$?; [ $rc -le 1 ] || { echo \"exit $rc\"; exit 1; }"
                   render ${out} ${arg_COMMAND})
  set_tests_properties(browser_${name}_render PROPERTIES FIXTURES_SETUP browser_${name}
                       TIMEOUT 900 LABELS browser)
  add_test(NAME browser_${name}
           COMMAND html_check --chromium ${LIGHTLAB_CHROMIUM} --screenshot-dir ${artefacts}/${name}
                   ${arg_PAGES})
  set_tests_properties(browser_${name} PROPERTIES FIXTURES_REQUIRED browser_${name}
                       SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)
endfunction()

# The gallery's contact sheet (small images: what matters is that each one loads).
set(gallery ${CMAKE_CURRENT_BINARY_DIR}/gallery)
browser_pages(gallery ${gallery} PAGES index.html
              COMMAND $<TARGET_FILE:lightlab> gallery --out ${gallery} --size 96x96)
# The conformance report: its index and a scene's page.
set(conform ${CMAKE_CURRENT_BINARY_DIR}/conform)
browser_pages(conform ${conform} PAGES index.html ambient/index.html
              COMMAND $<TARGET_FILE:lightlab> conform ambient lambert-kd --out ${conform}
                      --size 64x64 --expected ${PROJECT_SOURCE_DIR}/tests/expected_deviations.json)
# The main job's report (--quick: small images, one timed run): its front page and every
# stage's page under it.
set(report ${CMAKE_CURRENT_BINARY_DIR}/report)
browser_pages(report ${report}
              PAGES index.html gallery/index.html conform/index.html conform/spot/index.html
                    study/index.html stability/index.html
              COMMAND $<TARGET_FILE:lightlab> report --out ${report} --quick
                      --expected ${PROJECT_SOURCE_DIR}/tests/expected_deviations.json
                      --stability-expected ${PROJECT_SOURCE_DIR}/tests/expected_stability.json)
