# tests/: one folder per room under test. Each registers its own CTest tests.
find_package(GTest REQUIRED)
include(GoogleTest)
if(WBC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

foreach(dir common codegen qp hal sim controller firmware timing suite can_vm fuzz operator can_e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
