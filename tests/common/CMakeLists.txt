# tests/common: pieces several test folders link. wbc_test_alloc_guard: the allocator
# interposer (count or abort on heap use) of the no-allocation tests.
add_library(wbc_test_alloc_guard STATIC alloc_guard.cpp)
target_include_directories(wbc_test_alloc_guard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
wbc_warnings(wbc_test_alloc_guard)
# Under ASan the guard uses the sanitizer's allocator hooks instead of replacing malloc/new.
target_compile_definitions(wbc_test_alloc_guard PUBLIC WBC_ALLOC_GUARD_HOOKS=$<BOOL:${WBC_SANITIZE}>)
