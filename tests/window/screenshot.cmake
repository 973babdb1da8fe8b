# The scripted window without UI against `lightlab render`: the same pixels (8-bit, exactly).
file(MAKE_DIRECTORY ${OUT})
execute_process(
  COMMAND ${XVFB_RUN} -a ${LIGHTLAB} window ${SCENE} --no-ui --frames 3
          --screenshot ${OUT}/window.png
  RESULT_VARIABLE code ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "lightlab window exited ${code}:\n${err}")
endif()
execute_process(COMMAND ${LIGHTLAB} render ${SCENE} -o ${OUT}/osmesa.png
  RESULT_VARIABLE code ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "lightlab render exited ${code}:\n${err}")
endif()
# idiff -fail 0 -failpercent 0: any channel of any pixel that differs fails.
execute_process(COMMAND ${IDIFF} -fail 0 -failpercent 0 -warn 0 ${OUT}/window.png ${OUT}/osmesa.png
  RESULT_VARIABLE code OUTPUT_VARIABLE out)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "the window's pixels differ from OSMesa's (idiff ${code}):\n${out}")
endif()
message(STATUS "${SCENE}: identical\n${out}")
