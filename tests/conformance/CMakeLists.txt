# The lightlab command itself from CTest: info, render, gallery, and the conformance comparison
# over the gallery with the checked-in list of known GL deviations (this is the conformance CI).
set(ll $<TARGET_FILE:lightlab>)
set(out ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME cli.info COMMAND ${ll} info)
set_tests_properties(cli.info PROPERTIES PASS_REGULAR_EXPRESSION "osmesa / llvmpipe: llvmpipe")

add_test(NAME cli.render_png COMMAND ${CMAKE_COMMAND} -DLL=${ll} -DOUT=${out}/render
  -P ${CMAKE_CURRENT_SOURCE_DIR}/render_check.cmake)

add_test(NAME cli.gallery COMMAND ${ll} gallery --out ${out}/gallery --size 128x128)
set_tests_properties(cli.gallery PROPERTIES PASS_REGULAR_EXPRESSION "gallery: [0-9]+ scenes")

add_test(NAME conformance.gallery COMMAND ${ll} conform --out ${out}/conform
  --expected ${PROJECT_SOURCE_DIR}/tests/expected_deviations.json --junit ${out}/conform.xml)
set_tests_properties(conformance.gallery PROPERTIES TIMEOUT 900)

# The same over the third GL, zink on lavapipe (docs/zink.md): raster and probe levels, no vertex
# level. 32 s measured on 2 loaded cores (llvmpipe's run above: 48 s); label `zink`, so that
# `ctest -LE zink` leaves it out. Skipped where lavapipe's Vulkan ICD is not installed.
add_test(NAME conformance.gallery.zink COMMAND bash -c
  "[ -f /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] || { echo 'SKIP: no lavapipe Vulkan ICD (apt-get install mesa-vulkan-drivers): zink not run'; exit 77; }; exec \"$0\" conform --driver zink --report \"$1\" --expected \"$2\" --junit \"$3\""
  ${ll} ${out}/conform-zink ${PROJECT_SOURCE_DIR}/tests/expected_deviations.json
  ${out}/conform-zink.xml)
set_tests_properties(conformance.gallery.zink PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77
  LABELS zink)
