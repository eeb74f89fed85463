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

# Every paragraph citation in the code, the params files and the READMEs names a heading or
# paragraph that exists (scripts/check_citations.py), so a renamed or moved paragraph shows.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs_citations
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_citations.py ${CMAKE_SOURCE_DIR})
  set_tests_properties(docs_citations PROPERTIES LABELS docs SKIP_RETURN_CODE 77)
endif()
