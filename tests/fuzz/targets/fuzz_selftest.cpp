// tests/fuzz — the harness's own check: this target aborts on an input starting
// with "CRASH" (its seed). CTest fuzz.harness_detects_crash runs it with WILL_FAIL,
// so a run_fuzz.sh that stopped reporting crashes would turn the suite red.
//
// Room: tests (fuzz). Host clang build only.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size >= 5 && std::memcmp(data, "CRASH", 5) == 0) std::abort();
  return 0;
}
