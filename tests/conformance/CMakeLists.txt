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
