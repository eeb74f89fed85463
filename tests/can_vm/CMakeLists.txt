# tests/can_vm: the SocketCAN backend against a real kernel CAN stack. CTest
# `can_vm` (label can_vm) boots Debian 12's linux-image-amd64 under
# qemu-system-x86_64 with a busybox initramfs, creates vcan0 (FD) and vcan1
# (classic), loads uinput + joydev, and runs every guest executable of WBC_CAN_VM_GUESTS inside it
# (README.md: how to add one). Skips (exit 77) only when qemu is not installed.
# The guest is an x86_64 VM: host builds only (not the aarch64 cross build, not
# the bare float build).
if(CMAKE_CROSSCOMPILING OR NOT WBC_HOST_TOOLS OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  return()
endif()
# The guests are static executables for a busybox initramfs: no ASan runtime there.
if(WBC_SANITIZE)
  message(STATUS "tests/can_vm: not in the sanitizer build (static guest executables)")
  return()
endif()
set(WBC_CAN_VM_GUESTS "")

# can_vm_guest(NAME SOURCES... [LIBS lib...]): a statically linked gtest executable
# that runs inside the VM; its exit code is its result.
function(can_vm_guest name)
  cmake_parse_arguments(G "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${G_SOURCES} ${G_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${G_LIBS} GTest::gtest GTest::gtest_main)
  target_link_options(${name} PRIVATE -static)
  wbc_warnings(${name})
  set(WBC_CAN_VM_GUESTS ${WBC_CAN_VM_GUESTS} ${name} PARENT_SCOPE)
endfunction()

can_vm_guest(can_vm_guest_socketcan SOURCES guest_socketcan.cpp LIBS wbc_can)
# the joystick reader against the kernel's joydev (a uinput gamepad)
if(TARGET wbc_operator)
  can_vm_guest(can_vm_guest_joystick SOURCES guest_joystick.cpp LIBS wbc_operator)
endif()

# can-utils for the interop case (scripts/deps.sh test installs can-utils); without
# them the guest's CanUtilsInterop case fails and says so.
set(host_bins "")
foreach(tool cansend candump)
  find_program(WBC_${tool}_EXE ${tool})
  if(WBC_${tool}_EXE)
    list(APPEND host_bins --host-bin ${WBC_${tool}_EXE})
  endif()
endforeach()

set(guest_files "")
foreach(g ${WBC_CAN_VM_GUESTS})
  list(APPEND guest_files $<TARGET_FILE:${g}>)
endforeach()
add_test(NAME can_vm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_can_vm.sh
                 --cache ${CMAKE_BINARY_DIR}/can_vm_cache
                 --work ${CMAKE_CURRENT_BINARY_DIR}/vm
                 --timeout 240 ${host_bins} ${guest_files})
set_tests_properties(can_vm PROPERTIES LABELS can_vm SKIP_RETURN_CODE 77 TIMEOUT 400
                     RESOURCE_LOCK can_vm)
