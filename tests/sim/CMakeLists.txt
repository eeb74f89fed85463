# tests/sim: the MuJoCo host simulator (sim_host/) and the stand-in controller.
if(NOT TARGET wbc_sim)
  return()
endif()

add_executable(test_sim_parts test_sim_parts.cpp)
target_link_libraries(test_sim_parts PRIVATE wbc_sim wbc_robots GTest::gtest_main)
wbc_warnings(test_sim_parts)
gtest_discover_tests(test_sim_parts DISCOVERY_TIMEOUT 30 PROPERTIES LABELS sim)

add_executable(test_stand test_stand.cpp)
target_link_libraries(test_stand PRIVATE wbc_stand wbc_controller wbc_app_params wbc_robots
                                         GTest::gtest_main)
target_compile_definitions(test_stand PRIVATE WBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wbc_warnings(test_stand)
gtest_discover_tests(test_stand DISCOVERY_TIMEOUT 30 PROPERTIES LABELS sim)

add_executable(test_sim_closed_loop test_sim_closed_loop.cpp)
target_link_libraries(test_sim_closed_loop PRIVATE wbc_sim GTest::gtest_main)
wbc_warnings(test_sim_closed_loop)
gtest_discover_tests(test_sim_closed_loop DISCOVERY_TIMEOUT 30 PROPERTIES LABELS sim TIMEOUT 120)

# The published descriptions (../shared/models; robots/CMakeLists.txt): only when registered.
if(WBC_PUBLISHED_MODELS)
  add_executable(test_sim_published test_sim_published.cpp)
  target_link_libraries(test_sim_published PRIVATE wbc_sim wbc_robots GTest::gtest_main)
  wbc_warnings(test_sim_published)
  # One CTest entry (the 4 cases, ~4 s): gtest_discover_tests splits a label list.
  add_test(NAME sim.published COMMAND test_sim_published)
  set_tests_properties(sim.published PROPERTIES LABELS "sim;closed_loop;published" TIMEOUT 120)
endif()

add_test(NAME sim.bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:wbc-sim> ${PROJECT_SOURCE_DIR}/robots)
set_tests_properties(sim.bad_input PROPERTIES LABELS sim TIMEOUT 60)

if(WBC_BUILD_BENCHMARKS)
  add_executable(bench_sim bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE wbc_sim benchmark::benchmark)
  wbc_warnings(bench_sim)
endif()

add_test(NAME sim.plot_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_smoke.sh $<TARGET_FILE:wbc-sim>
                 ${PROJECT_SOURCE_DIR}/sim_host/plot_log.py)
set_tests_properties(sim.plot_smoke PROPERTIES LABELS sim TIMEOUT 60)
