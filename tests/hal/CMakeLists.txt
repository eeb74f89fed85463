# tests/hal: the HAL interface (lifecycle, validation, torque law).
add_executable(test_hal test_hal.cpp)
target_link_libraries(test_hal PRIVATE wbc_hal GTest::gtest_main)
wbc_warnings(test_hal)
gtest_discover_tests(test_hal DISCOVERY_TIMEOUT 30 PROPERTIES LABELS hal)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/can/CMakeLists.txt AND TARGET wbc_can)
  add_subdirectory(can)
endif()
