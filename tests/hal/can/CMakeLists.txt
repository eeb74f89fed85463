# tests/hal/can: the CAN transports below CanIface (kernel bytes, userspace transport,
# SocketCAN's failure path on a kernel without CAN). The SocketCAN backend itself
# runs against vcan in tests/can_vm (label can_vm).
add_executable(test_can_transport test_can_wire.cpp test_userspace_can.cpp)
target_link_libraries(test_can_transport PRIVATE wbc_can GTest::gtest_main)
wbc_warnings(test_can_transport)
gtest_discover_tests(test_can_transport DISCOVERY_TIMEOUT 30 PROPERTIES LABELS can)

if(WBC_BUILD_BENCHMARKS)
  add_executable(bench_can_transport bench_can_transport.cpp)
  target_link_libraries(bench_can_transport PRIVATE wbc_can benchmark::benchmark)
  wbc_warnings(bench_can_transport)
endif()
