# tests/firmware: firmware-level tests that need no simulator and no host-only
# library, so they cross-build and run under qemu-aarch64 (toolchain/cross-test.sh).
#
#   firmware.TickNoAlloc.*     the HyQ controller tick, 8500 ticks on synthetic sensors,
#                              linked with an allocator that aborts on any use after
#                              start-up; death tests prove the guard fires
#   cross.elf_machine          the test binaries are ELF64 LE of the target machine
#                              (aarch64: e_machine 183; host x86-64: 62), header read
#                              directly; cross.elf_machine_rejects_foreign must fail
#   firmware.embedded_flags    every firmware-core / HAL translation unit is compiled
#                              with -fno-exceptions -fno-rtti (compile_commands.json)
add_executable(test_tick_no_alloc test_tick_no_alloc.cpp)
target_link_libraries(test_tick_no_alloc PRIVATE wbc_controller wbc_robots wbc_app_params wbc_test_alloc_guard
                                                 GTest::gtest_main)
target_compile_definitions(test_tick_no_alloc PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
wbc_warnings(test_tick_no_alloc)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  target_compile_definitions(test_tick_no_alloc PRIVATE WBC_TEST_EMULATED=1)  # death-test style
endif()
gtest_discover_tests(test_tick_no_alloc TEST_PREFIX "firmware." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS firmware)

# ELF machine of the binaries this build produced, for the target processor.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(_em 183)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_em 62)
endif()
if(DEFINED _em)
  set(_bins $<TARGET_FILE:test_tick_no_alloc>)
  foreach(t test_hal test_wbc qp_tests)
    if(TARGET ${t})
      list(APPEND _bins $<TARGET_FILE:${t}>)
    endif()
  endforeach()
  add_test(NAME cross.elf_machine
           COMMAND ${CMAKE_COMMAND} "-DFILES=${_bins}" -DMACHINE=${_em}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_elf_machine.cmake)
  # The check can fail: cmake itself (a build-machine binary) is not of the target
  # machine in a cross build; in a native build a text file stands in.
  if(CMAKE_CROSSCOMPILING)
    set(_foreign ${CMAKE_COMMAND})
  else()
    set(_foreign ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
  endif()
  add_test(NAME cross.elf_machine_rejects_foreign
           COMMAND ${CMAKE_COMMAND} -DFILES=${_foreign} -DMACHINE=${_em}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_elf_machine.cmake)
  set_tests_properties(cross.elf_machine_rejects_foreign PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(cross.elf_machine cross.elf_machine_rejects_foreign PROPERTIES LABELS cross)
endif()

# -fno-exceptions -fno-rtti on every firmware-core / HAL translation unit, read from
# this build's compile_commands.json; the _rejects_ test proves the check can fail.
add_test(NAME firmware.embedded_flags
         COMMAND ${CMAKE_COMMAND} -DDB=${CMAKE_BINARY_DIR}/compile_commands.json
                 -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_embedded_flags.cmake)
set(SRC ${PROJECT_SOURCE_DIR})
configure_file(bad_compile_commands.json ${CMAKE_CURRENT_BINARY_DIR}/bad_compile_commands.json @ONLY)
add_test(NAME firmware.embedded_flags_rejects_missing_flags
         COMMAND ${CMAKE_COMMAND} -DDB=${CMAKE_CURRENT_BINARY_DIR}/bad_compile_commands.json
                 -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_embedded_flags.cmake)
set_tests_properties(firmware.embedded_flags_rejects_missing_flags PROPERTIES
                     PASS_REGULAR_EXPRESSION "hal/b\\.cpp" FAIL_REGULAR_EXPRESSION "app/c\\.cpp")
set_tests_properties(firmware.embedded_flags firmware.embedded_flags_rejects_missing_flags
                     PROPERTIES LABELS firmware)
