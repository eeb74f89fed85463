# tests/can_e2e: wbc-firmware + wbc-can-emulator over the userspace CAN transport (label
# can_e2e): the trot acceptance and fault injection. Real time (1 kHz): 8-25 s each,
# ~125 s for the 9 (more when a run is repeated after a measured machine stall).
if(NOT TARGET wbc-firmware OR NOT TARGET wbc-can-emulator OR NOT TARGET wbc-command
   OR NOT TARGET wbc-canlog)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "tests/can_e2e: no python3 (scripts/deps.sh test installs it): can_e2e tests not added")
  return()
endif()
foreach(s trot drop1 drop10 delay silent busoff corrupt cmd_timeout sigint)
  add_test(NAME can_e2e.${s}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/can_e2e.py ${s}
                   $<TARGET_FILE:wbc-firmware> $<TARGET_FILE:wbc-can-emulator>
                   $<TARGET_FILE:wbc-command> $<TARGET_FILE:wbc-canlog>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # one at a time and alone (RUN_SERIAL: no other test competes for the 2 cores): each runs
  # two real-time processes (and binds its own UDP port); up to 5 attempts of 8-25 s
  set_tests_properties(can_e2e.${s} PROPERTIES LABELS "can;can_e2e" TIMEOUT 150
                       RESOURCE_LOCK can_e2e RUN_SERIAL TRUE)
endforeach()
