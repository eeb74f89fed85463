# tests/controller: unit tests of the controller pieces, and (with the generated
# models and the simulator) closed-loop tests.
add_executable(test_controller_units test_gait.cpp test_params.cpp)
target_link_libraries(test_controller_units PRIVATE wbc_gait wbc_app_params GTest::gtest_main)
target_compile_definitions(test_controller_units PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
wbc_warnings(test_controller_units)
gtest_discover_tests(test_controller_units)

add_executable(test_wbc test_wbc.cpp test_qp_health.cpp)
target_link_libraries(test_wbc PRIVATE wbc_wbc wbc_robots wbc_app_params GTest::gtest_main)
target_compile_definitions(test_wbc PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
wbc_warnings(test_wbc)
gtest_discover_tests(test_wbc)

# Closed loop in the simulator (issue 5 checks 1-3, 5, 7): needs wbc_sim (MuJoCo).
if(TARGET wbc_sim AND TARGET wbc_robots)
  add_executable(test_contact_estimate test_contact_estimate.cpp)
  target_link_libraries(test_contact_estimate PRIVATE wbc_sim wbc_controller wbc_app_params GTest::gtest_main)
  target_compile_definitions(test_contact_estimate PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  wbc_warnings(test_contact_estimate)
  gtest_discover_tests(test_contact_estimate DISCOVERY_TIMEOUT 30 PROPERTIES LABELS closed_loop TIMEOUT 600)
  add_executable(test_closed_loop test_closed_loop.cpp)
  target_link_libraries(test_closed_loop PRIVATE wbc_sim wbc_controller wbc_app_params GTest::gtest_main)
  target_compile_definitions(test_closed_loop PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  wbc_warnings(test_closed_loop)
  gtest_discover_tests(test_closed_loop DISCOVERY_TIMEOUT 30 PROPERTIES LABELS closed_loop TIMEOUT 600)

  # Zero heap allocations inside Controller::tick (malloc/new interposed in this binary).
  add_executable(test_no_alloc test_no_alloc.cpp)
  target_link_libraries(test_no_alloc PRIVATE wbc_sim wbc_controller wbc_app_params wbc_robots
                                              wbc_test_alloc_guard GTest::gtest_main)
  target_compile_definitions(test_no_alloc PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  wbc_warnings(test_no_alloc)
  gtest_discover_tests(test_no_alloc DISCOVERY_TIMEOUT 30 PROPERTIES LABELS closed_loop TIMEOUT 600)

  # The controller's output depends on nothing but what the robot measures.
  add_executable(test_no_ground_truth test_no_ground_truth.cpp)
  target_link_libraries(test_no_ground_truth PRIVATE wbc_sim wbc_controller wbc_app_params wbc_robots GTest::gtest_main)
  target_compile_definitions(test_no_ground_truth PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  wbc_warnings(test_no_ground_truth)
  gtest_discover_tests(test_no_ground_truth DISCOVERY_TIMEOUT 30 PROPERTIES LABELS closed_loop TIMEOUT 600)

  if(WBC_BUILD_BENCHMARKS)
    # One controller tick on sensor states recorded from a trot (not a test).
    add_executable(bench_tick bench_tick.cpp)
    target_link_libraries(bench_tick PRIVATE wbc_sim wbc_controller wbc_app_params wbc_robots benchmark::benchmark)
    target_compile_definitions(bench_tick PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    wbc_warnings(bench_tick)
  endif()
endif()

# S3 against ALGLIB (independent two-level solve); uses the QP tests' ALGLIB helper.
if(TARGET wbc_qp_testutil)
  add_executable(test_s3 test_s3.cpp)
  target_link_libraries(test_s3 PRIVATE wbc_wbc wbc_robots wbc_app_params wbc_qp_testutil
                                        GTest::gtest_main)
  target_compile_definitions(test_s3 PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  wbc_warnings(test_s3)
  gtest_discover_tests(test_s3)
endif()

# A WPG-only test (no simulator): the gait library, the generated models and the committed
# robots/*/params.yaml (WBC_SOURCE_DIR), listed as "gait.*" under the gait label.
function(wbc_wpg_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE wbc_gait wbc_robots wbc_app_params GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  wbc_warnings(${name})
  gtest_discover_tests(${name} TEST_PREFIX "gait." PROPERTIES LABELS gait)
endfunction()

# Rough-terrain trot timing (issue 8): roughness from the touch-downs, trot frequency.
wbc_wpg_test(test_rough_gait)

# Trot's next support line (issue 8, helper C session 5): gait/trot_support.hpp.
add_executable(test_trot_support test_trot_support.cpp)
target_link_libraries(test_trot_support PRIVATE wbc_gait GTest::gtest_main)
wbc_warnings(test_trot_support)
gtest_discover_tests(test_trot_support TEST_PREFIX "gait." PROPERTIES LABELS gait)

# Swing collision reflex and the rough-ground trot apex (issue 8).
wbc_wpg_test(test_swing_reflex)
wbc_wpg_test(test_stability_margins)

# The crawl's lateral sway (issue 8): gait/crawl_sway.hpp and its use in the WPG.
wbc_wpg_test(test_crawl_sway)

# Host program (not a test): records S1 instances of a simulated HyQ trot into tests/data/qp
# (`record_qp tests/data/qp`); the QP tests replay every file there.
if(TARGET wbc_sim AND TARGET wbc_qp_testutil)
  add_executable(record_qp record_qp.cpp)
  target_link_libraries(record_qp PRIVATE wbc_sim wbc_controller wbc_app_params wbc_robots
                                          wbc_qp_testutil)
  target_compile_definitions(record_qp PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  wbc_warnings(record_qp)
endif()

# Mode machine and faults on synthetic sensor data (no simulator).
add_executable(test_safety test_safety.cpp)
target_link_libraries(test_safety PRIVATE wbc_controller wbc_robots wbc_app_params GTest::gtest_main)
target_compile_definitions(test_safety PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
wbc_warnings(test_safety)
gtest_discover_tests(test_safety)

# Issue 5 item 4: the paper's Figure 9 experiment with Table 3 computed from ground truth.
# Every row must be at or below the paper's mean except the two foot-Z rows measured above
# it, which are held to the stated allowances (README: the stance references carry the
# height loop of eq. 31-32 as an offset from the feet). A regression in any row fails.
if(TARGET wbc-sim AND TARGET wbc-table3)
  add_test(NAME fig9_table3
           COMMAND sh -c "$<TARGET_FILE:wbc-sim> --robot hyq --controller wbc --quiet --scenario ${CMAKE_SOURCE_DIR}/sim_host/scenarios/fig9_walk_orientation_height.txt --log fig9_table3.csv > /dev/null && $<TARGET_FILE:wbc-table3> fig9_table3.csv --from 2 --check --allow RH-Z=0.0025 --allow LF-Z=0.0025"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fig9_table3 PROPERTIES LABELS closed_loop TIMEOUT 600)
endif()

# Issue 6: S1 <-> S3 switch at run time without a torque jump (simulated trot).
if(TARGET wbc_sim AND TARGET wbc_robots)
  add_executable(test_stack_switch test_stack_switch.cpp)
  target_link_libraries(test_stack_switch PRIVATE wbc_sim wbc_controller wbc_app_params wbc_robots GTest::gtest_main)
  target_compile_definitions(test_stack_switch PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  wbc_warnings(test_stack_switch)
  gtest_discover_tests(test_stack_switch DISCOVERY_TIMEOUT 30 PROPERTIES LABELS closed_loop TIMEOUT 600)
endif()

# Issue 8: terrain estimator against known planes, outliers, < 3 / collinear footholds;
# swing frame on the plane; push-recovery and workspace bounds (no simulator).
add_executable(test_terrain_estimator test_terrain_estimator.cpp)
target_link_libraries(test_terrain_estimator PRIVATE wbc_estimation wbc_gait GTest::gtest_main)
wbc_warnings(test_terrain_estimator)
gtest_discover_tests(test_terrain_estimator)

wbc_wpg_test(test_slope_posture)

wbc_wpg_test(test_step_up)

wbc_wpg_test(test_trail_governor)

wbc_wpg_test(test_height_rise)

# Straight-knee guard (issue 8 session 26): gait/joint_range.hpp, the published ANYmal B's
# case only where it is registered.
wbc_wpg_test(test_joint_range)
if(WBC_PUBLISHED_MODELS)
  target_compile_definitions(test_joint_range PRIVATE WBC_PUBLISHED_MODELS=1)
endif()

wbc_wpg_test(test_foothold_mean_velocity)

wbc_wpg_test(test_speed_loop)
