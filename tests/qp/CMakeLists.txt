# tests/qp: QP solver tests (issue 3). ALGLIB (Debian libalglib-dev) is the reference.
find_library(WBC_ALGLIB_LIB NAMES alglib)
find_path(WBC_ALGLIB_INCLUDE libalglib/optimization.h)
if(NOT WBC_ALGLIB_LIB OR NOT WBC_ALGLIB_INCLUDE)
  message(WARNING "tests/qp: ALGLIB (libalglib-dev) not found, QP tests and benchmark skipped")
  return()
endif()

add_library(wbc_qp_testutil STATIC qp_test_util.cpp s1_generator.cpp)
target_include_directories(wbc_qp_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(wbc_qp_testutil SYSTEM PUBLIC ${WBC_ALGLIB_INCLUDE})
target_link_libraries(wbc_qp_testutil PUBLIC wbc_qp_io ${WBC_ALGLIB_LIB})
wbc_warnings(wbc_qp_testutil)
# S1 instances from the generated HyQ model when it is part of the build (robots/).
if(TARGET wbc_model_hyq)
  target_sources(wbc_qp_testutil PRIVATE s1_hyq.cpp)
  target_link_libraries(wbc_qp_testutil PUBLIC wbc_model_hyq)
  target_compile_definitions(wbc_qp_testutil PUBLIC WBC_QP_HAVE_HYQ=1)
endif()

add_executable(qp_tests test_qp_random.cpp test_qp_degenerate.cpp test_qp_alglib.cpp test_qp_s1.cpp
                        test_qp_io.cpp test_qp_budget.cpp test_base_elimination.cpp)
target_link_libraries(qp_tests PRIVATE wbc_qp_testutil wbc_wbc GTest::gtest_main)
target_compile_definitions(qp_tests PRIVATE WBC_QP_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data/qp")
wbc_warnings(qp_tests)
gtest_discover_tests(qp_tests TEST_PREFIX "qp." DISCOVERY_TIMEOUT 60)

# Separate binary: it replaces malloc / operator new to count allocations during solve().
add_executable(qp_alloc_tests test_qp_alloc.cpp)
target_link_libraries(qp_alloc_tests PRIVATE wbc_qp_testutil wbc_test_alloc_guard GTest::gtest_main)
wbc_warnings(qp_alloc_tests)
gtest_discover_tests(qp_alloc_tests TEST_PREFIX "qp." DISCOVERY_TIMEOUT 60)

# Regenerates tests/data/qp (run by hand; the files are committed).
add_executable(qp_make_data make_qp_data.cpp)
target_link_libraries(qp_make_data PRIVATE wbc_qp_testutil)
wbc_warnings(qp_make_data)

if(WBC_BUILD_BENCHMARKS)
  add_executable(bench_qp bench_qp.cpp)
  target_link_libraries(bench_qp PRIVATE wbc_qp_testutil benchmark::benchmark)
  wbc_warnings(bench_qp)
endif()
