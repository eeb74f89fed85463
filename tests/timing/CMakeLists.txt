# tests/timing: the real-time set-up library (wbc_rt), the sensor-log format and
# wbc-timing. Label `timing`. No timing figure is asserted (speed belongs to the
# tool's report, not to tests).
#
#   timing.Rt.*   firmware/app/rt: named results with errno, absolute-deadline grid,
#                 overrun skipping (about 0.2 s)
add_executable(test_rt test_rt.cpp)
target_link_libraries(test_rt PRIVATE wbc_rt GTest::gtest_main)
target_include_directories(test_rt PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
wbc_warnings(test_rt)
gtest_discover_tests(test_rt TEST_PREFIX "timing." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS timing)
