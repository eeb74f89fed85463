// tests/common — one allocator interposer for every test that must see heap use.
//
// Room: tests (host and cross builds; glibc only). Linking wbc_test_alloc_guard into a
// test binary replaces malloc / calloc / realloc / free / aligned_alloc / memalign /
// valloc / posix_memalign and every replaceable operator new / delete with versions that
// forward to glibc's own entry points (__libc_malloc, ...) and, while the guard is set,
// count the call or abort the process. In sanitizer builds (WBC_ALLOC_GUARD_HOOKS) ASan owns
// the allocator and the guard listens through its malloc/free hooks (every entry point is then
// reported as "malloc" or "free").
//
//   kOff    forward only (start-up, test set-up)
//   kCount  count allocations and non-null frees (allocations(), frees()), remember the
//           name of the last allocating entry point (lastAllocation())
//   kAbort  the first allocation or non-null free writes "wbc-no-alloc: <function> after
//           start-up" to stderr with write(2) and calls abort() (SIGABRT)
#pragma once

namespace wbc::test {

enum class AllocGuard : int { kOff = 0, kCount = 1, kAbort = 2 };

/// Sets the guard (thread-safe; the counts are kept across changes).
void setAllocGuard(AllocGuard mode);
/// Zeroes both counts.
void resetAllocCounts();
/// Allocations seen while the guard was kCount.
long allocations();
/// Non-null frees / deletes seen while the guard was kCount.
long frees();
/// Name of the last allocating entry point seen while counting ("malloc", "operator new",
/// ...), or "" if none. Static storage.
const char* lastAllocation();

/// RAII: counts from construction (counts zeroed) to destruction (guard back to kOff).
class CountAllocations {
 public:
  CountAllocations() {
    resetAllocCounts();
    setAllocGuard(AllocGuard::kCount);
  }
  ~CountAllocations() { setAllocGuard(AllocGuard::kOff); }
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
};

}  // namespace wbc::test
