// The controller's QP outcome policy (firmware/controller/qp_health.hpp, issue 7): a
// budget-limited (kPartial) tick neither faults nor counts as a failure on its own, a QP
// that stays unconverged does fault, and failures keep their two-in-a-row rule.
#include <gtest/gtest.h>

#include "controller/qp_health.hpp"

namespace wbc {
namespace {

constexpr int kMaxFailures = 2, kMaxUnconverged = 20;

TEST(QpHealth, BudgetLimitedTicksBetweenOptimalOnesNeverFault) {
  QpHealth h;
  for (int k = 0; k < 1000; ++k) {
    // A touch-down that needs three ticks to converge, every 10 ticks.
    const WbcStatus s = (k % 10) < 3 ? WbcStatus::kPartial : WbcStatus::kOk;
    EXPECT_FALSE(h.update(s, kMaxFailures, kMaxUnconverged)) << k;
  }
  EXPECT_FALSE(QpHealth::usable(WbcStatus::kPartial));  // the last optimal x is held
  EXPECT_TRUE(QpHealth::usable(WbcStatus::kOk));
  EXPECT_TRUE(QpHealth::usable(WbcStatus::kFallback));
  EXPECT_FALSE(QpHealth::usable(WbcStatus::kFailed));
}

TEST(QpHealth, PersistentNonConvergenceFaultsAtTheLimit) {
  QpHealth h;
  for (int k = 1; k < kMaxUnconverged; ++k)
    EXPECT_FALSE(h.update(WbcStatus::kPartial, kMaxFailures, kMaxUnconverged)) << k;
  EXPECT_TRUE(h.update(WbcStatus::kPartial, kMaxFailures, kMaxUnconverged));
  h.reset();
  EXPECT_FALSE(h.update(WbcStatus::kPartial, kMaxFailures, kMaxUnconverged));
}

TEST(QpHealth, FailuresStillTripTwoInARowAndAPartialTickDoesNotResetThem) {
  QpHealth h;
  EXPECT_FALSE(h.update(WbcStatus::kFailed, kMaxFailures, kMaxUnconverged));
  EXPECT_TRUE(h.update(WbcStatus::kFailed, kMaxFailures, kMaxUnconverged));
  h.reset();
  EXPECT_FALSE(h.update(WbcStatus::kFailed, kMaxFailures, kMaxUnconverged));
  EXPECT_FALSE(h.update(WbcStatus::kPartial, kMaxFailures, kMaxUnconverged));
  EXPECT_TRUE(h.update(WbcStatus::kFailed, kMaxFailures,
                       kMaxUnconverged));  // 2 failures, no optimum between
  h.reset();
  EXPECT_FALSE(h.update(WbcStatus::kFailed, kMaxFailures, kMaxUnconverged));
  EXPECT_FALSE(h.update(WbcStatus::kOk, kMaxFailures, kMaxUnconverged));  // an optimum resets
  EXPECT_FALSE(h.update(WbcStatus::kFailed, kMaxFailures, kMaxUnconverged));
}

TEST(QpHealth, MixedPartialAndFailedTicksCountTowardsNonConvergence) {
  QpHealth h;
  bool tripped = false;
  for (int k = 0; k < kMaxUnconverged && !tripped; ++k)
    tripped =
        h.update(k % 3 == 0 ? WbcStatus::kFailed : WbcStatus::kPartial, 1000, kMaxUnconverged);
  EXPECT_TRUE(tripped);
  EXPECT_EQ(h.unconverged, kMaxUnconverged);
}

}  // namespace
}  // namespace wbc
