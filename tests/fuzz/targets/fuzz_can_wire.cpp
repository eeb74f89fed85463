// tests/fuzz — libFuzzer target: kernel frame bytes -> CanFrame (hal/can/can_wire).
// Any input: no crash, no UB (ASan + UBSan); a decoded frame re-encodes to a frame
// that decodes equal (the round trip), carries no data past len, and its id fits
// its format. A CanFrame built from the input that encodeWire() accepts decodes back.
//
// Room: tests (fuzz). Host clang build only.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hal/can/can_wire.hpp"

using namespace wbc::hal::can;

namespace {
void check(bool ok) {
  if (!ok) std::abort();  // an invariant failed: libFuzzer reports it as a crash
}
bool same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.extended == b.extended && a.rtr == b.rtr && a.error == b.error &&
         a.fd == b.fd && a.brs == b.brs && a.len == b.len && a.data == b.data;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  for (bool fd_allowed : {false, true}) {
    CanFrame f;
    if (decodeWire(data, size, fd_allowed, f) != WireError::kOk) continue;
    check(f.len <= (f.fd ? CanFrame::kMaxFdLen : CanFrame::kMaxClassicLen));
    for (std::size_t i = f.len; i < f.data.size(); ++i) check(f.data[i] == 0);
    check(f.error || (f.extended ? f.id <= 0x1FFFFFFFu : f.id <= 0x7FFu));
    const ErrorInfo e = classifyError(f);
    check(f.error || e.classes == 0);
    FilterList fl;
    fl.add(CanFilter::standard(f.id));
    (void)filtersAccept(fl, f);
    if (f.error) continue;  // error frames come from the controller; never sent
    WireFrame w;
    check(encodeWire(f, fd_allowed, w) == CanResult::kOk);
    CanFrame back;
    check(decodeWire(w.bytes.data(), w.size, fd_allowed, back) == WireError::kOk);
    if (f.rtr) f.data.fill(0);
    check(same(f, back));
  }
  // the send direction: a frame with arbitrary fields
  if (size >= 8) {
    CanFrame g;
    std::uint32_t id = 0;
    std::memcpy(&id, data, 4);
    g.id = id;
    g.extended = data[4] & 1;
    g.rtr = data[4] & 2;
    g.error = data[4] & 4;
    g.fd = data[4] & 8;
    g.brs = data[4] & 16;
    g.len = data[5];
    const std::size_t n = size - 8 < g.data.size() ? size - 8 : g.data.size();
    std::memcpy(g.data.data(), data + 8, n);
    WireFrame w;
    const bool fd_allowed = data[6] & 1;
    if (encodeWire(g, fd_allowed, w) == CanResult::kOk) {
      check(validateForSend(g, fd_allowed) == CanResult::kOk);
      CanFrame back;
      check(decodeWire(w.bytes.data(), w.size, fd_allowed, back) == WireError::kOk);
      check(back.id == g.id && back.len == g.len && back.fd == g.fd);
      if (!g.rtr) check(std::memcmp(back.data.data(), g.data.data(), g.len) == 0);
    }
  }
  return 0;
}
