# tests/operator: operator input of the deployment binary (firmware/app/operator).
if(NOT TARGET wbc_operator)
  return()
endif()
find_package(ZLIB REQUIRED)  # independent CRC-32 reference
add_executable(test_operator test_operator.cpp)
target_link_libraries(test_operator PRIVATE wbc_operator ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(test_operator PRIVATE WBC_COMMAND_EXE="$<TARGET_FILE:wbc-command>")
add_dependencies(test_operator wbc-command)
wbc_warnings(test_operator)
gtest_discover_tests(test_operator DISCOVERY_TIMEOUT 30 PROPERTIES LABELS operator)
