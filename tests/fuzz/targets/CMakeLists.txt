# tests/fuzz/targets: the libFuzzer sub-build (clang, -fsanitize=fuzzer,address,undefined).
# Configured and built by ../CMakeLists.txt as an ExternalProject with clang++; it
# compiles the decoders' own sources from the main tree (no other project code),
# so it stays small and fast. One executable per decoder: wbc_fuzz_target().
cmake_minimum_required(VERSION 3.22)
project(wbc_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz/targets needs clang++ (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
endif()
get_filename_component(WBC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(san -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
function(wbc_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${WBC_ROOT} ${WBC_ROOT}/firmware ${WBC_ROOT}/firmware/app)
  target_link_libraries(${name} PRIVATE Eigen3::Eigen)
  target_compile_options(${name} PRIVATE ${san} -g -O1 -Wall -Wextra -Werror)
  target_link_options(${name} PRIVATE ${san})
endfunction()

# kernel struct can_frame / canfd_frame bytes -> CanFrame (both transports)
wbc_fuzz_target(fuzz_can_wire fuzz_can_wire.cpp ${WBC_ROOT}/hal/can/can_wire.cpp)
# UDP operator command packet decoder + sequence rule
wbc_fuzz_target(fuzz_command_packet fuzz_command_packet.cpp
                ${WBC_ROOT}/firmware/app/operator/command_packet.cpp)
# Linux joystick struct js_event decoder + the reader's state update
wbc_fuzz_target(fuzz_js_event fuzz_js_event.cpp
                ${WBC_ROOT}/firmware/app/operator/joystick.cpp
                ${WBC_ROOT}/firmware/app/operator/udp_command.cpp
                ${WBC_ROOT}/firmware/app/operator/command_packet.cpp)
# the harness's self-check (must crash on its seed)
wbc_fuzz_target(fuzz_selftest fuzz_selftest.cpp)
# the userspace transport's receive path (recvmsg, cmsg, decode, bus-off) on a socketpair
wbc_fuzz_target(fuzz_userspace_rx fuzz_userspace_rx.cpp ${WBC_ROOT}/hal/can/can_wire.cpp
                ${WBC_ROOT}/hal/can/frame_socket.cpp ${WBC_ROOT}/hal/can/userspace_can.cpp)
# MIT-mode reply decoder + the CAN Hal's receive path (issue 9, can-fw)
wbc_fuzz_target(fuzz_mit_reply fuzz_mit_reply.cpp ${WBC_ROOT}/hal/can/mit_codec.cpp
                ${WBC_ROOT}/hal/can/joint_map.cpp ${WBC_ROOT}/hal/can/can_hal.cpp
                ${WBC_ROOT}/hal/can/can_wire.cpp ${WBC_ROOT}/hal/hal.cpp)
