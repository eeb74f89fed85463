// Issue 6: switching S1 <-> S3 at run time while trotting gives no torque jump: the
// torque change across the switch tick is no larger than the ordinary tick-to-tick change
// of the trot, and the robot keeps walking.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim_rig.hpp"

namespace wbc::test {
namespace {

TEST(StackSwitch, S1ToS3AndBackWithoutTorqueJump) {
  sim::WorldConfig cfg;
  std::string err;
  ASSERT_TRUE(nominalWorldConfig("hyq", cfg, err)) << err;
  SimRig rig;
  ASSERT_TRUE(rig.init(cfg, err)) << err;
  sim::Scenario sc;
  sim::CommandEvent e0;
  e0.cmd.gait = Gait::kStand;
  sc.events.push_back(e0);
  sim::CommandEvent e1;
  e1.t = 2;
  e1.cmd.gait = Gait::kTrot;
  e1.cmd.vx = 0.2;
  sc.events.push_back(e1);
  VecJ prev = VecJ::Zero();
  double max_ordinary = 0, max_switch = 0;
  int switches = 0;
  for (int k = 0; k < 12000; ++k) {
    // Switch stacks every 1.5 s once trotting, at various gait phases.
    const bool do_switch = k >= 4000 && (k - 4000) % 1500 == 0;
    if (do_switch) {
      rig.controller().setStack(switches % 2 == 0);
      ++switches;
    }
    rig.step(sc);
    const VecJ tau = rig.actuation().tau_ff;
    if (k > 3000) {
      const double d = (tau - prev).cwiseAbs().maxCoeff();
      if (do_switch)
        max_switch = std::max(max_switch, d);
      else
        max_ordinary = std::max(max_ordinary, d);
    }
    prev = tau;
    if (k > 2500) {
      ASSERT_EQ(rig.controller().mode(), Mode::kActive) << "not active at tick " << k;
    }
  }
  EXPECT_GE(switches, 5);
  EXPECT_GT(max_ordinary, 0);
  EXPECT_LE(max_switch, max_ordinary) << "torque step at a stack switch " << max_switch
                                      << " N m vs ordinary " << max_ordinary << " N m";
  std::printf("max torque change per tick: at a switch %.2f N m, otherwise %.2f N m\n", max_switch,
              max_ordinary);
}

}  // namespace
}  // namespace wbc::test
