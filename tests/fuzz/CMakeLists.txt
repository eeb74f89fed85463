# tests/fuzz: libFuzzer targets on every decoder (README.md). The targets build in a
# clang sub-build (ExternalProject of targets/, part of the normal build); CTest
# fuzz.<target> (label fuzz) runs each for WBC_FUZZ_SECONDS over its committed seed
# corpus corpus/<target>/ and fails on a crash.
if(CMAKE_CROSSCOMPILING OR NOT WBC_HOST_TOOLS)
  return()
endif()
set(WBC_FUZZ_SECONDS 20 CACHE STRING "Time each fuzz target runs in CTest [s]")
set(WBC_FUZZ_TARGETS fuzz_can_wire fuzz_command_packet fuzz_js_event fuzz_userspace_rx
                     fuzz_mit_reply)

find_program(WBC_FUZZ_CLANGXX NAMES clang++-14 clang++)
set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/targets)
if(WBC_FUZZ_CLANGXX)
  include(ExternalProject)
  set(byproducts "")
  foreach(t ${WBC_FUZZ_TARGETS} fuzz_selftest)
    list(APPEND byproducts ${fuzz_bin}/${t})
  endforeach()
  set(launcher "")
  if(CMAKE_CXX_COMPILER_LAUNCHER)
    set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
  endif()
  ExternalProject_Add(wbc_fuzz_targets
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/targets
    BINARY_DIR ${fuzz_bin}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${WBC_FUZZ_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
               -DEigen3_DIR=${Eigen3_DIR} ${launcher}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON  # the sources live outside targets/: let its own build decide
    BUILD_BYPRODUCTS ${byproducts}
    USES_TERMINAL_BUILD OFF)
else()
  message(WARNING "clang++ not found: the fuzz tests will fail (scripts/deps.sh test installs clang)")
endif()

foreach(t ${WBC_FUZZ_TARGETS})
  add_test(NAME fuzz.${t}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${fuzz_bin}/${t}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_BINARY_DIR}/run/${t}
                   ${WBC_FUZZ_SECONDS})
  set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
add_test(NAME fuzz.harness_detects_crash
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh --expect-crash ${fuzz_bin}/fuzz_selftest
                 ${CMAKE_CURRENT_SOURCE_DIR}/selftest_corpus ${CMAKE_CURRENT_BINARY_DIR}/run/selftest 5)
set_tests_properties(fuzz.harness_detects_crash PROPERTIES LABELS fuzz TIMEOUT 120)
