// tests/common — the allocator interposer (see alloc_guard.hpp).
#include "alloc_guard.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>

extern "C" {
// glibc's allocator entry points (exported by libc.so.6 on x86-64 and aarch64 for this use).
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t m);
void* __libc_realloc(void* p, std::size_t n);
void __libc_free(void* p);
void* __libc_memalign(std::size_t align, std::size_t n);
}

namespace {
std::atomic<int> g_mode{0};
std::atomic<long> g_allocs{0};
std::atomic<long> g_frees{0};
std::atomic<const char*> g_last{""};

[[noreturn]] void die(const char* what) {
  g_mode.store(0);
  const char pre[] = "wbc-no-alloc: ";
  const char post[] = " after start-up\n";
  (void)!::write(2, pre, sizeof(pre) - 1);
  (void)!::write(2, what, std::strlen(what));
  (void)!::write(2, post, sizeof(post) - 1);
  std::abort();
}

/// Called on every allocating entry. Allocation-free.
inline void onAlloc(const char* what) {
  const int m = g_mode.load(std::memory_order_relaxed);
  if (m == 0) return;
  if (m == 2) die(what);
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  g_last.store(what, std::memory_order_relaxed);
}
inline void onFree(const void* p, const char* what) {
  if (p == nullptr) return;
  const int m = g_mode.load(std::memory_order_relaxed);
  if (m == 0) return;
  if (m == 2) die(what);
  g_frees.fetch_add(1, std::memory_order_relaxed);
}

#if !WBC_ALLOC_GUARD_HOOKS
void* alignedImpl(std::size_t align, std::size_t n) {
  return __libc_memalign(std::max(align, sizeof(void*)), n == 0 ? 1 : n);
}
void* newImpl(std::size_t n, const char* what) {
  onAlloc(what);
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* newAligned(std::size_t n, std::align_val_t a, const char* what) {
  onAlloc(what);
  void* p = alignedImpl(static_cast<std::size_t>(a), n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void deleteImpl(void* p, const char* what) {
  onFree(p, what);
  __libc_free(p);
}
#endif
}  // namespace

namespace wbc::test {
void setAllocGuard(AllocGuard mode) { g_mode.store(static_cast<int>(mode)); }
void resetAllocCounts() {
  g_allocs.store(0);
  g_frees.store(0);
  g_last.store("");
}
long allocations() { return g_allocs.load(); }
long frees() { return g_frees.load(); }
const char* lastAllocation() { return g_last.load(); }
}  // namespace wbc::test

#if WBC_ALLOC_GUARD_HOOKS
// Sanitizer build: ASan owns malloc and operator new (a second definition would take its
// allocations away from it), so the guard listens through ASan's allocator hooks instead,
// called on every allocation and free whatever the entry point (the name reported is
// "malloc" / "free" for all of them).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void mallocHook(const volatile void*, std::size_t) { onAlloc("malloc"); }
void freeHook(const volatile void* p) { onFree(const_cast<const void*>(p), "free"); }
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(&mallocHook, &freeHook);
}  // namespace
#else
extern "C" {
void* malloc(std::size_t n) noexcept {
  onAlloc("malloc");
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) noexcept {
  onAlloc("calloc");
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) noexcept {
  onAlloc("realloc");
  return __libc_realloc(p, n);
}
void free(void* p) noexcept {
  onFree(p, "free");
  __libc_free(p);
}
void* aligned_alloc(std::size_t align, std::size_t n) noexcept {
  onAlloc("aligned_alloc");
  return __libc_memalign(align, n);
}
void* memalign(std::size_t align, std::size_t n) noexcept {
  onAlloc("memalign");
  return __libc_memalign(align, n);
}
void* valloc(std::size_t n) noexcept {
  onAlloc("valloc");
  return __libc_memalign(4096, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) noexcept {
  onAlloc("posix_memalign");
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(align, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

void* operator new(std::size_t n) { return newImpl(n, "operator new"); }
void* operator new[](std::size_t n) { return newImpl(n, "operator new[]"); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  onAlloc("operator new(nothrow)");
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  onAlloc("operator new[](nothrow)");
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return newAligned(n, a, "operator new(align)");
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return newAligned(n, a, "operator new[](align)");
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  onAlloc("operator new(align, nothrow)");
  return alignedImpl(static_cast<std::size_t>(a), n);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  onAlloc("operator new[](align, nothrow)");
  return alignedImpl(static_cast<std::size_t>(a), n);
}
void operator delete(void* p) noexcept { deleteImpl(p, "operator delete"); }
void operator delete[](void* p) noexcept { deleteImpl(p, "operator delete[]"); }
void operator delete(void* p, std::size_t) noexcept { deleteImpl(p, "operator delete"); }
void operator delete[](void* p, std::size_t) noexcept { deleteImpl(p, "operator delete[]"); }
void operator delete(void* p, const std::nothrow_t&) noexcept { deleteImpl(p, "operator delete"); }
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  deleteImpl(p, "operator delete[]");
}
void operator delete(void* p, std::align_val_t) noexcept { deleteImpl(p, "operator delete"); }
void operator delete[](void* p, std::align_val_t) noexcept { deleteImpl(p, "operator delete[]"); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  deleteImpl(p, "operator delete");
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  deleteImpl(p, "operator delete[]");
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  deleteImpl(p, "operator delete");
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  deleteImpl(p, "operator delete[]");
}
#endif
