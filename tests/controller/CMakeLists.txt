# tests/controller: unit tests of the controller pieces, and (with the generated
# models and the simulator) closed-loop tests.
add_executable(test_controller_units test_gait.cpp test_params.cpp)
target_link_libraries(test_controller_units PRIVATE wbc_gait wbc_app_params GTest::gtest_main)
target_compile_definitions(test_controller_units PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
wbc_warnings(test_controller_units)
gtest_discover_tests(test_controller_units)

add_executable(test_wbc test_wbc.cpp)
target_link_libraries(test_wbc PRIVATE wbc_wbc wbc_robots wbc_app_params GTest::gtest_main)
target_compile_definitions(test_wbc PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
wbc_warnings(test_wbc)
gtest_discover_tests(test_wbc)
