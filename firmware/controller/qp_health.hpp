// firmware/controller — what a tick's QP outcome means for the safety (issue 7).
//
// Room: firmware core (tick path); plain ints, no allocation. Kept apart from
// Controller so the policy is unit-tested on its own (tests/controller/test_qp_health.cpp).
#pragma once

#include "wbc/wbc_solver.hpp"

namespace wbc {

/// Consecutive-tick counters of the QP outcome and the fault decision:
///  * kFailed: no usable solution, the last good one is held; max_failures in a row trip.
///  * kPartial (step budget reached): the last optimal solution is held, as for a failure
///    (the GI iterate violates the rows not yet entered by hundreds of N in the recorded
///    logs, tests/timing/README.md "Deterministic figures"), but it is not a failure on its own (a
///    rough-terrain touch-down may need two or three ticks to converge): the failure count
///    is kept, and max_unconverged ticks in a row without an optimal QP trip.
///  * kOk / kFallback: both counters restart.
struct QpHealth {
  int failures = 0;     ///< consecutive kFailed ticks (a kPartial tick keeps the count)
  int unconverged = 0;  ///< consecutive ticks without an optimal QP (kPartial or kFailed)

  void reset() { failures = unconverged = 0; }
  /// Returns true if the safety must trip (fault::kQpFailure -> damping).
  bool update(WbcStatus s, int max_failures, int max_unconverged) {
    if (s == WbcStatus::kFailed) {
      ++failures;
      ++unconverged;
    } else if (s == WbcStatus::kPartial) {
      ++unconverged;
    } else {
      failures = 0;
      unconverged = 0;
    }
    return failures >= max_failures || unconverged >= max_unconverged;
  }
  /// The tick's solution is applied (otherwise the last optimal one is held).
  static bool usable(WbcStatus s) { return s == WbcStatus::kOk || s == WbcStatus::kFallback; }
};

}  // namespace wbc
