// firmware/app — a lock-free single-producer single-consumer ring of fixed-size records.
//
// Room: deployment binary; push() is on the loop path: no heap, no locks, no system
// call, wait-free (one acquire load, one copy, one release store). The consumer (the
// logger thread) pops at its own pace; when the ring is full push() refuses the record
// and counts it (the loop never waits for the disk).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace wbc::app {

template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");

 public:
  /// Producer only. false (and counted) when full.
  bool push(const T& v) {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= N) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    buf_[h & (N - 1)] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  /// Consumer only. false when empty.
  bool pop(T& out) {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    out = buf_[t & (N - 1)];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  /// Records refused because the ring was full.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::array<T, N> buf_{};
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace wbc::app
