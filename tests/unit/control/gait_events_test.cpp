#include <gtest/gtest.h>

#include <memory>

#include "legtune/control/controller.hpp"
#include "simple_walker.hpp"
#include "support/test_models.hpp"

// Stance and swing switch on the load with hysteresis (docs/controller.md): loaded above
// load_on_N, unloaded below load_off_N, and a load between the two keeps whatever state the leg
// is in, so a load hovering near one threshold cannot chatter between stance and swing.

namespace legtune::control {
namespace {

struct Walk {
  std::unique_ptr<ControllerModel> model =
      std::make_unique<ControllerModel>(test::make_controller_model());
  std::unique_ptr<Controller> controller = std::make_unique<Controller>(*model);
  test::SimpleWalker walker;
  double t = 0.0;
  ControllerOutputs step(double load_N) {
    ControllerInputs in = walker.at(t);
    in.load_N = load_N;
    ControllerOutputs out;
    controller->step(in, out);
    t += in.dt_s;
    return out;
  }
  ControllerOutputs walk() { return step(walker.at(t).load_N); }
  void walk_until_phase(double s) {
    while (walker.phase(t) < s - 1e-9 || walker.phase(t) > s + 0.01) walk();
  }
};

TEST(GaitEvents, LoadBetweenTheThresholdsKeepsTheCurrentState) {
  Walk w;
  const DeviceSettings& d = w.model->device;
  const double between = 0.5 * (d.load_on_N + d.load_off_N);
  ASSERT_GT(between, d.load_off_N);
  ASSERT_LT(between, d.load_on_N);
  while (w.t < 4 * w.walker.period_s) w.walk();
  // Mid-swing (the walker's load is zero there), a load between the thresholds: still swing.
  w.walk_until_phase(0.75);
  ASSERT_EQ(w.walk().joints[0].mode, JointMode::kSwing);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(w.step(between).joints[0].mode, JointMode::kSwing) << k;
  // Above load_on_N: heel strike, stance, phase back to 0.
  const ControllerOutputs hs = w.step(d.load_on_N + 5.0);
  EXPECT_EQ(hs.joints[0].mode, JointMode::kStance);
  EXPECT_EQ(hs.phase, 0.0);
  // Walk on to late stance (past min_swing_phase), then the load sags between the thresholds:
  // still stance; below load_off_N: swing.
  w.walk_until_phase(0.0);
  w.walk_until_phase(0.5);
  ASSERT_EQ(w.walk().joints[0].mode, JointMode::kStance);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(w.step(between).joints[0].mode, JointMode::kStance) << k;
  EXPECT_EQ(w.step(d.load_off_N - 5.0).joints[0].mode, JointMode::kSwing);
}

}  // namespace
}  // namespace legtune::control
