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
#                               fields, the replay reproduces every recorded command bit for bit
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

