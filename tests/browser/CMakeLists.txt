# HTML reports in a real browser: html_check opens any HTML file in headless Chromium and fails
# on an image that does not load, a console error, an uncaught exception, a failed request or
# a broken local link; it keeps a full-page screenshot as the test's artefact.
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

# The gallery's contact sheet (small images: what matters is that each one loads).
add_test(NAME browser_gallery_render
         COMMAND lightlab gallery --out ${CMAKE_CURRENT_BINARY_DIR}/gallery --size 96x96)
set_tests_properties(browser_gallery_render PROPERTIES FIXTURES_SETUP browser_gallery)
add_test(NAME browser_gallery
         COMMAND html_check --chromium ${LIGHTLAB_CHROMIUM}
                 --screenshot ${artefacts}/gallery.png ${CMAKE_CURRENT_BINARY_DIR}/gallery/index.html)
set_tests_properties(browser_gallery PROPERTIES FIXTURES_REQUIRED browser_gallery)
# Once conform / report write HTML, each gets the same two tests here: render, then check.

set_tests_properties(browser_detects_faults browser_gallery PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS browser)
file(MAKE_DIRECTORY ${artefacts})
