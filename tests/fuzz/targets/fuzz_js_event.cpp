// tests/fuzz — libFuzzer target: the Linux joystick struct js_event decoder and the
// reader's state update (firmware/app/operator/joystick). The input is a stream of
// 8-byte events: no crash, no UB; decoded fields match the bytes; every axis stays
// in [-1, 1] whatever the stream.
//
// Room: tests (fuzz). Host clang build only.
#include <linux/joystick.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "operator/joystick.hpp"

using namespace wbc::op;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  JsEvent e;
  (void)decodeJsEvent(data, size, e);  // any length
  JoystickReader reader;               // never opened: apply() only
  for (std::size_t at = 0; at + 8 <= size; at += 8) {
    if (decodeJsEvent(data + at, 8, e) != JsDecode::kOk) continue;
    js_event k{};
    std::memcpy(&k, data + at, 8);
    check(e.value == k.value && e.number == k.number && e.time_ms == k.time);
    check(e.axis == ((k.type & ~JS_EVENT_INIT) == JS_EVENT_AXIS));
    reader.apply(e);
  }
  for (int i = -1; i <= kMaxAxes; ++i) {
    const float v = reader.axis(i);
    check(std::isfinite(v) && v >= -1.f && v <= 1.f);
  }
  return 0;
}
