# lightlab window without a display: exit code 3, and a message naming both ways out.
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
          ${LIGHTLAB} window intro-terms --frames 1
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 3)
  message(FATAL_ERROR "exit code ${code}, expected 3 (environment)\n${err}")
endif()
foreach(needle "xvfb-run" "lightlab render")
  string(FIND "${err}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the message does not name '${needle}':\n${err}")
  endif()
endforeach()
message(STATUS "exit 3: ${err}")
