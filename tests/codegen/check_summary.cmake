# --summary prints the model (12 joints in LF..RH x HAA..KFE order, masses,
# feet at zero angles) and, without --out, writes nothing.
# -DGEN -DURDF -DNAME -DWORK -DMASS=<expected total mass text>
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${GEN} --urdf ${URDF} --name ${NAME} --summary
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit ${rc}: ${err}")
endif()
message(STATUS "${out}")
foreach(want "total mass ${MASS} kg" " 0 LF HAA" " 2 LF KFE" " 3 RF HAA" " 6 LH HAA" "11 RH KFE"
             "feet at zero joint angles" "LF LF_foot" "RH RH_foot")
  string(FIND "${out}" "${want}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "summary lacks '${want}'")
  endif()
endforeach()
file(GLOB produced ${WORK}/*)
if(produced)
  message(FATAL_ERROR "--summary without --out wrote files: ${produced}")
endif()
