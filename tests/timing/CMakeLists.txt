# tests/timing: the real-time set-up library (wbc_rt), the sensor-log format and
# wbc-timing. Label `timing`. No timing figure is asserted (speed belongs to the
# tool's report, not to tests). Run time of the whole label: about 2 s.
#
#   timing.Rt.*                 firmware/app/rt: named results with errno, absolute-deadline
#                               grid, overrun skipping (about 0.2 s)
#   timing.SensorLog.*          log round trip bit for bit, documented byte offsets, damaged
#                               files rejected by name, uncommitted writer leaves nothing
#   timing.record_short         wbc-sim --record-sensors: HyQ trot, 2.3 s (fixture; host only)
#   timing.replay_json          wbc-timing on that log, 2 passes: --json has the expected
#                               fields (incl. the own cost / excess split and the build),
#                               the replay reproduces every recorded command bit for bit
#   timing.replay_tick          --replay-tick: one tick alone, output equal to the recording
#   timing.replay_committed     the committed < 1 MB log (tests/data/timing), also under qemu
#   timing.bad_input            missing / truncated / foreign files, wrong robot, wrong params,
#                               bad options: exit 2, a clear message, no report written
#   timing.cyclic               --cyclic 0.2: 200 wake-ups at 1 kHz, JSON fields
#   timing.sizes                --sizes --json
add_executable(test_rt test_rt.cpp)
target_link_libraries(test_rt PRIVATE wbc_rt GTest::gtest_main)
target_include_directories(test_rt PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
wbc_warnings(test_rt)
gtest_discover_tests(test_rt TEST_PREFIX "timing." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS timing)

add_executable(test_sensor_log test_sensor_log.cpp)
target_link_libraries(test_sensor_log PRIVATE wbc_sensor_log GTest::gtest_main)
wbc_warnings(test_sensor_log)
gtest_discover_tests(test_sensor_log TEST_PREFIX "timing." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS timing)

set(_exe $<TARGET_FILE:wbc-timing>)
set(_dir ${CMAKE_CURRENT_BINARY_DIR})
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_json.cmake)
set(_data ${PROJECT_SOURCE_DIR}/tests/data/timing)
set(_emu ${CMAKE_CROSSCOMPILING_EMULATOR})

# The committed log (no simulator needed: runs in the cross build under qemu too).
add_test(NAME timing.replay_committed
         COMMAND ${CMAKE_COMMAND} -DEXE=${_exe} "-DEMU=${_emu}"
                 "-DARGS=${_data}/hyq_trot_short.wbclog;--params;${_data}/hyq_fast_standup.yaml;--passes;1;--sizes"
                 -DJSON=${_dir}/committed.json -DCHECK=${_check}
                 "-DCHECKS=mode=replay;ticks_timed=850;logs.0.ticks=850;logs.0.robot=hyq;tick_wbc.count=#;stages.qp_solve.median_us=#;sizes.Controller=#;logs.0.final_mode=active"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake)
add_test(NAME timing.bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh ${_exe} ${_data}/hyq_trot_short.wbclog
                 ${_data}/hyq_fast_standup.yaml ${PROJECT_SOURCE_DIR}/robots/anymal/params.yaml
                 ${_dir}/bad_input ${_emu})
add_test(NAME timing.cyclic
         COMMAND ${CMAKE_COMMAND} -DEXE=${_exe} "-DEMU=${_emu}" "-DARGS=--cyclic;0.2"
                 -DJSON=${_dir}/cyclic.json -DCHECK=${_check}
                 "-DCHECKS=mode=cyclic;period_us=1000;wakeups=200;latency.count=200;latency.max_us=*;conditions.sched_fifo.requested=OFF"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake)
add_test(NAME timing.sizes
         COMMAND ${CMAKE_COMMAND} -DEXE=${_exe} "-DEMU=${_emu}" "-DARGS=--sizes"
                 -DJSON=${_dir}/sizes.json -DCHECK=${_check}
                 "-DCHECKS=sizes.Controller=#;sizes.WbcStack=#;sizes.qp::S1rWorkspace=#"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake)
set_tests_properties(timing.replay_committed timing.bad_input timing.cyclic timing.sizes
                     PROPERTIES LABELS timing TIMEOUT 300)

# A log recorded now by the simulator (host builds only).
if(TARGET wbc-sim)
  set(_short ${_dir}/short.wbclog)
  add_test(NAME timing.record_short
           COMMAND wbc-sim --robot hyq --controller wbc --gait trot --vx 0.3 --duration 2.3
                   --quiet --record-sensors ${_short})
  set_tests_properties(timing.record_short PROPERTIES FIXTURES_SETUP timing_short_log)
  add_test(NAME timing.replay_json
           COMMAND ${CMAKE_COMMAND} -DEXE=${_exe} "-DARGS=${_short};--passes;2"
                   -DJSON=${_dir}/replay.json -DCHECK=${_check}
                   "-DCHECKS=tool=wbc-timing;mode=replay;passes=2;logs.0.ticks=2300;ticks_timed=4600;logs.0.replay_identical_ticks==logs.0.ticks;logs.0.replay_mode_mismatches=0;logs.0.final_mode=active;tick.median_us=#;tick.p999_us=#;tick.max_us=#;tick_wbc.count=#;stages.estimation.median_us=#;stages.model.median_us=#;stages.gait.median_us=#;stages.qp_build.median_us=#;stages.qp_solve.p999_us=#;stages.torques.max_us=#;worst.tick=*;worst.log=*;conditions.mlockall.requested=OFF;conditions.cpus_online=#;conditions.march=*;conditions.vector_isa=*;tick_own_cost.count=2300;tick_excess.count==ticks_timed;tick_own_cost.min_us==tick.min_us;tick_own_cost.median_us=#;tick_excess.p999_us=*"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake)
  add_test(NAME timing.replay_tick
           COMMAND ${CMAKE_COMMAND} -DEXE=${_exe} "-DARGS=--replay-tick;2000;${_short};--repeat;50"
                   -DJSON=${_dir}/replay_tick.json -DCHECK=${_check}
                   "-DCHECKS=mode=replay_tick;tick_index=2000;repeats=50;identical_to_recording=50;wbc=ON;tick.count=50"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_and_check.cmake)
  set_tests_properties(timing.record_short timing.replay_json timing.replay_tick
                       PROPERTIES LABELS timing TIMEOUT 300)
  set_tests_properties(timing.replay_json timing.replay_tick
                       PROPERTIES FIXTURES_REQUIRED timing_short_log)
endif()

# The JSON checker can fail: a wrong value, a missing key and an unequal pair each must.
foreach(_bad "a.b.1=3" "a.c=*" "a.b.0==a.b.1" "ok=OFF")
  string(MAKE_C_IDENTIFIER "${_bad}" _id)
  add_test(NAME timing.check_json_rejects_${_id}
           COMMAND ${CMAKE_COMMAND} -DFILE=${CMAKE_CURRENT_SOURCE_DIR}/check_json_sample.json
                   "-DCHECKS=a.b.0=1;${_bad}" -P ${_check})
  set_tests_properties(timing.check_json_rejects_${_id} PROPERTIES WILL_FAIL TRUE LABELS timing)
endforeach()
add_test(NAME timing.check_json_accepts
         COMMAND ${CMAKE_COMMAND} -DFILE=${CMAKE_CURRENT_SOURCE_DIR}/check_json_sample.json
                 "-DCHECKS=a.b.0=1;a.b.1=#;ok=ON;a.b=*" -P ${_check})
set_tests_properties(timing.check_json_accepts PROPERTIES LABELS timing)

# wbc-qp-sequence (firmware/app/timing/wbc_qp_sequence.cpp): the committed log's S1 problems
# re-solved by the solver alone must all come back optimal; a missing log is named.
add_test(NAME timing.qp_sequence_committed
         COMMAND ${_emu} $<TARGET_FILE:wbc-qp-sequence> ${_data}/hyq_trot_short.wbclog --params
                 ${_data}/hyq_fast_standup.yaml)
set_tests_properties(timing.qp_sequence_committed PROPERTIES LABELS timing TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "S1 solves \\(budget 0, warm-started\\): [1-9][0-9]* optimal, 0 budget_reached, 0 other")
add_test(NAME timing.qp_sequence_bad_input
         COMMAND ${_emu} $<TARGET_FILE:wbc-qp-sequence> ${_dir}/no_such_log.wbclog)
set_tests_properties(timing.qp_sequence_bad_input PROPERTIES LABELS timing TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "no_such_log.wbclog': cannot read")
