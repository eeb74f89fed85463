# Build options and the project's warning/sanitizer flags.
option(WBC_HOST_TOOLS "Build host-only tools (wbc-codegen, wbc-sim, oracles)" ON)
option(WBC_BUILD_TESTS "Build the test suite" ON)
option(WBC_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)
option(WBC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(WBC_USE_FLOAT "Firmware scalar is float instead of double" OFF)
option(WBC_STACK_USAGE "Firmware libraries also write -fstack-usage (.su) and -fcallgraph-info=su (.ci) files (scripts/tick_stack.sh)" OFF)
set(WBC_MARCH "" CACHE STRING
    "Target CPU of every target (-march=VALUE), e.g. x86-64-v3 for an AVX2 + FMA robot computer; empty = the compiler's default (x86-64: SSE2)")
set(WBC_CODEGEN_EXECUTABLE "" CACHE FILEPATH
    "Host-built wbc-codegen to use instead of building one (cross builds)")

if(CMAKE_CROSSCOMPILING)
  set(WBC_HOST_TOOLS OFF CACHE BOOL "" FORCE)
endif()

if(WBC_MARCH)
  # The solver's kernels are fixed-length column operations over 24-30 doubles (issue 7):
  # 256-bit FMA instead of SSE2's 128-bit multiply + add takes ~25 % of the heavy ticks'
  # instructions (tests/timing/README.md "Deterministic figures"). Every target gets it, so
  # the simulator's recorded logs and the replayed tick come from one build.
  include(CheckCXXCompilerFlag)
  string(MAKE_C_IDENTIFIER "WBC_MARCH_OK_${WBC_MARCH}" _wbc_march_ok)
  check_cxx_compiler_flag("-march=${WBC_MARCH}" ${_wbc_march_ok})
  if(NOT ${_wbc_march_ok})
    message(FATAL_ERROR "WBC_MARCH=${WBC_MARCH}: ${CMAKE_CXX_COMPILER} rejects -march=${WBC_MARCH}")
  endif()
  add_compile_options(-march=${WBC_MARCH})
endif()

if(WBC_SANITIZE)
  # -fno-sanitize=vptr: UBSan's dynamic-type check needs RTTI in every object, and the
  # firmware and HAL libraries are built without it (wbc_embedded): the apps that use them
  # would not link. -Wno-maybe-uninitialized: GCC documents false positives of that warning
  # under -fsanitize=address (libstdc++'s std::regex/std::function in the host tools); the
  # sanitizers themselves check what it guesses at. (scripts/sanitize.sh)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# Warnings as errors for the project's own targets (not for third-party code).
function(wbc_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor -Wold-style-cast
                                           -Wcast-align -Wnull-dereference -Werror)
endfunction()

# Firmware and HAL libraries: no exceptions, no RTTI (the tick throws nothing).
function(wbc_embedded target)
  wbc_warnings(${target})
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
  if(WBC_STACK_USAGE)
    # Per-function frame sizes and the static call graph, next to each object file.
    target_compile_options(${target} PRIVATE -fstack-usage -fcallgraph-info=su)
  endif()
  if(WBC_USE_FLOAT)
    target_compile_definitions(${target} PUBLIC WBC_USE_FLOAT=1)
  endif()
endfunction()
