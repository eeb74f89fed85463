// tests/hal/can — Google Benchmark of the CAN transports below CanIface (not run by
// CTest: speed is measured, never asserted). One 12-joint tick on one bus is 12
// commands out and 12 replies in, so the per-frame cost here bounds the transport's
// share of the 1 ms tick.
//
//   build/tests/hal/can/bench_can_transport --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "hal/can/can_wire.hpp"
#include "hal/can/userspace_can.hpp"

namespace wbc::hal::can {
namespace {

CanFrame mitLike() {
  CanFrame f;
  f.id = 0x001;
  f.len = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * i);
  return f;
}

void BM_EncodeDecodeClassic(benchmark::State& st) {
  const CanFrame f = mitLike();
  WireFrame w;
  CanFrame out;
  for (auto _ : st) {
    encodeWire(f, true, w);
    benchmark::DoNotOptimize(decodeWire(w.bytes.data(), w.size, true, out));
  }
}
BENCHMARK(BM_EncodeDecodeClassic);

// one frame through a SOCK_SEQPACKET pair: send() + receive() (two system calls)
void BM_UserspacePairFrame(benchmark::State& st) {
  UserspaceCan a, b;
  if (!UserspaceCan::makePair(a, b).ok()) {
    st.SkipWithError("socketpair failed");
    return;
  }
  const CanFrame f = mitLike();
  CanFrame in;
  for (auto _ : st) {
    a.send(f);
    benchmark::DoNotOptimize(b.receive(in));
  }
}
BENCHMARK(BM_UserspacePairFrame);

// one tick's traffic on one leg bus: 3 commands out, 3 replies back
void BM_UserspacePairLegTick(benchmark::State& st) {
  UserspaceCan host, drv;
  if (!UserspaceCan::makePair(host, drv).ok()) {
    st.SkipWithError("socketpair failed");
    return;
  }
  const CanFrame f = mitLike();
  CanFrame in;
  for (auto _ : st) {
    for (int j = 0; j < 3; ++j) host.send(f);
    for (int j = 0; j < 3; ++j) {
      drv.receive(in);
      drv.send(in);
    }
    for (int j = 0; j < 3; ++j) benchmark::DoNotOptimize(host.receive(in));
  }
}
BENCHMARK(BM_UserspacePairLegTick);

}  // namespace
}  // namespace wbc::hal::can

BENCHMARK_MAIN();
