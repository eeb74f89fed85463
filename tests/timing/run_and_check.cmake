# Runs EXE (under EMU if set) with ARGS plus --json JSON, fails on a non-zero exit,
# then checks the JSON with check_json.cmake (CHECKS).
file(REMOVE "${JSON}")
execute_process(COMMAND ${EMU} ${EXE} ${ARGS} --json ${JSON} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} exited ${rc}")
endif()
set(FILE "${JSON}")
include(${CHECK})
