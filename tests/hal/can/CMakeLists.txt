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

# tests/hal/can: MIT codec, joint map / bus load, CAN Hal (label `can`).
add_executable(test_mit_codec test_mit_codec.cpp)
target_link_libraries(test_mit_codec PRIVATE wbc_hal_can_fw GTest::gtest_main)
wbc_warnings(test_mit_codec)
gtest_discover_tests(test_mit_codec DISCOVERY_TIMEOUT 30 PROPERTIES LABELS can)

# The same tests with the codec compiled under ASan + UBSan (abort on the first report).
add_executable(test_mit_codec_ubsan test_mit_codec.cpp ${PROJECT_SOURCE_DIR}/hal/can/mit_codec.cpp)
target_include_directories(test_mit_codec_ubsan PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(test_mit_codec_ubsan PRIVATE wbc_model_api GTest::gtest_main)
target_compile_options(test_mit_codec_ubsan PRIVATE -fsanitize=address,undefined -fno-sanitize=vptr -fno-rtti
                       -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(test_mit_codec_ubsan PRIVATE -fsanitize=address,undefined)
wbc_warnings(test_mit_codec_ubsan)
# the codec itself keeps the firmware's flags in this build too (firmware.embedded_flags)
set_source_files_properties(${PROJECT_SOURCE_DIR}/hal/can/mit_codec.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-exceptions;-fno-rtti")
add_test(NAME can.mit_codec_ubsan COMMAND test_mit_codec_ubsan)
set_tests_properties(can.mit_codec_ubsan PROPERTIES LABELS can)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  # LeakSanitizer cannot run under qemu-user ("does not work under ptrace"); ASan and UBSan do.
  set_tests_properties(can.mit_codec_ubsan PROPERTIES ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
endif()

add_executable(test_can_hal test_can_hal.cpp test_joint_map.cpp)
target_link_libraries(test_can_hal PRIVATE wbc_hal_can_fw GTest::gtest_main)
wbc_warnings(test_can_hal)
gtest_discover_tests(test_can_hal DISCOVERY_TIMEOUT 30 PROPERTIES LABELS can)

if(TARGET wbc_app_hardware AND TARGET wbc_robots)
  add_executable(test_hardware_yaml test_hardware_yaml.cpp)
  target_link_libraries(test_hardware_yaml PRIVATE wbc_app_hardware wbc_robots GTest::gtest_main)
  target_compile_definitions(test_hardware_yaml PRIVATE WBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  wbc_warnings(test_hardware_yaml)
  gtest_discover_tests(test_hardware_yaml DISCOVERY_TIMEOUT 30 PROPERTIES LABELS can)
endif()

if(TARGET wbc_app_canlog)
  add_executable(test_can_log test_can_log.cpp)
  target_link_libraries(test_can_log PRIVATE wbc_app_canlog GTest::gtest_main)
  wbc_warnings(test_can_log)
  gtest_discover_tests(test_can_log DISCOVERY_TIMEOUT 30 PROPERTIES LABELS can)
endif()

add_executable(test_can_hal_no_alloc test_can_hal_no_alloc.cpp)
target_link_libraries(test_can_hal_no_alloc PRIVATE wbc_hal_can_fw wbc_test_alloc_guard
                                                    GTest::gtest_main)
wbc_warnings(test_can_hal_no_alloc)
gtest_discover_tests(test_can_hal_no_alloc DISCOVERY_TIMEOUT 30 PROPERTIES LABELS can)
