# tests/operator: operator input of the deployment binary (firmware/app/operator).
if(NOT TARGET wbc_operator)
  return()
endif()
add_executable(test_operator test_operator.cpp)
target_link_libraries(test_operator PRIVATE wbc_operator GTest::gtest_main)
# zlib's crc32 as an independent CRC-32 reference where zlib is there (host builds;
# the aarch64 cross root has no zlib): the golden packet bytes check the CRC everywhere.
find_package(ZLIB QUIET)
if(ZLIB_FOUND AND NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(test_operator PRIVATE ZLIB::ZLIB)
  target_compile_definitions(test_operator PRIVATE WBC_TEST_HAVE_ZLIB=1)
endif()
# the test runs the CLI with system(): under the cross build's emulator when there is one
set(cli_prefix "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " cli_prefix)
  string(APPEND cli_prefix " ")
endif()
target_compile_definitions(test_operator
                           PRIVATE WBC_COMMAND_EXE="${cli_prefix}$<TARGET_FILE:wbc-command>")
add_dependencies(test_operator wbc-command)
wbc_warnings(test_operator)
gtest_discover_tests(test_operator DISCOVERY_TIMEOUT 30 PROPERTIES LABELS operator)
