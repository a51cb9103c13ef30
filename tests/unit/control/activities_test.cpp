// A model that holds one activity only (fitted from walking data alone, or from sit-stand trials
// alone): the controller starts in the activity it holds, and a request for the other is refused
// safely: the leg stays where it is and raises kActivityUnavailable every tick the request stands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "legtune/control/controller.hpp"
#include "legtune/control/model_binary.hpp"
#include "simple_walker.hpp"
#include "support/test_models.hpp"

namespace legtune::control {
namespace {

using test::SimpleWalker;

bool has(const ControllerOutputs& o, StatusFlag f) { return (o.status_flags & bit(f)) != 0; }

/// The test model with one activity removed (its pieces emptied, as the fitter leaves them).
GaitModel holding(bool walking, bool sit_stand) {
  GaitModel g = test::make_gait_model();
  g.activities = {walking, sit_stand};
  clear_unheld_pieces(g);
  return g;
}

/// Quiet standing on the leg, the inputs under which a mode change would happen.
ControllerInputs standing(const SimpleWalker& walker, ModeRequest request) {
  ControllerInputs in = walker.at(0.0);
  in.thigh_angle_rad = 0.02;
  in.thigh_velocity_rad_s = in.knee_velocity_rad_s = in.ankle_velocity_rad_s = 0.0;
  in.knee_angle_rad = 0.05;
  in.ankle_angle_rad = 0.0;
  in.load_N = 700.0;
  in.mode_request = request;
  return in;
}

TEST(ControllerActivities, AModelWithoutAnActivityIsValidOnlyWithItsFlagCleared) {
  GaitModel g = holding(true, false);
  EXPECT_TRUE(validate(g).ok()) << describe(validate(g));
  g.activities.sit_stand = true;  // claims sit-stand, has no sit-stand pieces
  EXPECT_FALSE(validate(g).ok());
  g.activities = {false, false};  // holds nothing
  const ValidationIssue none = validate(g);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(describe(none).find("activities"), std::string::npos) << describe(none);
}

TEST(ControllerActivities, WalkingOnlyModelRefusesSitStandAndKeepsWalking) {
  const auto model = std::make_unique<ControllerModel>(compile_controller_model(holding(true, false), 75.0));
  Controller c(*model);
  SimpleWalker walker;
  ControllerOutputs o;
  const ControllerInputs walk_still = standing(walker, ModeRequest::kWalk);
  for (int k = 0; k < 200; ++k) c.step(walk_still, o);  // settle (the first ticks ramp in)
  EXPECT_FALSE(has(o, StatusFlag::kActivityUnavailable));
  // Far longer than quiet_time_s under the very conditions that switch a full model.
  const ControllerInputs sit_request = standing(walker, ModeRequest::kSitStand);
  for (int k = 0; k < 600; ++k) {
    c.step(sit_request, o);
    ASSERT_EQ(o.activity, ActivityMode::kWalk) << k;
    ASSERT_TRUE(has(o, StatusFlag::kActivityUnavailable)) << k;
    ASSERT_NE(o.joints[0].mode, JointMode::kSitStand) << k;
    ASSERT_FALSE(has(o, StatusFlag::kModeChangePending)) << k;  // refused, not waiting
  }
  // It still walks: stance impedance under load, finite torque.
  EXPECT_EQ(o.joints[0].mode, JointMode::kStance);
  EXPECT_TRUE(std::isfinite(o.joints[0].torque_Nm));
  // The control case: the same inputs switch a model that holds sit-stand.
  const auto full = std::make_unique<ControllerModel>(test::make_controller_model());
  Controller both(*full);
  for (int k = 0; k < 200; ++k) both.step(walk_still, o);
  for (int k = 0; k < 600; ++k) both.step(sit_request, o);
  EXPECT_EQ(o.activity, ActivityMode::kSitStand);
  EXPECT_FALSE(has(o, StatusFlag::kActivityUnavailable));
}

TEST(ControllerActivities, SitStandOnlyModelStartsInSitStandAndRefusesWalking) {
  const auto model = std::make_unique<ControllerModel>(compile_controller_model(holding(false, true), 75.0));
  Controller c(*model);
  SimpleWalker walker;
  ControllerOutputs o;
  const ControllerInputs walk_request = standing(walker, ModeRequest::kWalk);
  for (int k = 0; k < 600; ++k) {
    c.step(walk_request, o);
    ASSERT_EQ(o.activity, ActivityMode::kSitStand) << k;
    ASSERT_TRUE(has(o, StatusFlag::kActivityUnavailable)) << k;
  }
  EXPECT_EQ(o.joints[0].mode, JointMode::kSitStand);
  EXPECT_NEAR(o.phase, model->sit_stand_phase.phase(0.02), 1e-12);
  const ControllerInputs sit_request = standing(walker, ModeRequest::kSitStand);
  c.step(sit_request, o);
  EXPECT_FALSE(has(o, StatusFlag::kActivityUnavailable));
  // reset() keeps the activity the model holds.
  c.reset();
  c.step(sit_request, o);
  EXPECT_EQ(o.activity, ActivityMode::kSitStand);
}

/// Steps `c` under fixed `in` while the offered model is swapped in and ramps in, and returns the
/// last outputs. Checks that the handover is the model ramp, not a quicker switch: the ramp flag
/// stands for model_ramp_time_s, and no tick moves the torque by more than twice the ramp's even
/// share (dt / T_ramp) of the whole swing of the torque (twice: the walking target moves with the
/// phase meanwhile). The 40 ms transition blend would move it five times as fast.
ControllerOutputs ramp_to_offered(Controller& c, const ControllerInputs& in, double ramp_s) {
  ControllerOutputs o;
  c.step(in, o);
  std::vector<double> torques{o.joints[0].torque_Nm};
  int ramping_ticks = 0;
  for (int k = 0; k < 400; ++k) {
    c.step(in, o);
    torques.push_back(o.joints[0].torque_Nm);
    ramping_ticks += has(o, StatusFlag::kModelRamping);
  }
  EXPECT_NEAR(ramping_ticks, ramp_s / in.dt_s, 1.0);
  const auto [lo, hi] = std::minmax_element(torques.begin(), torques.end());
  double largest_step = 0.0;
  for (std::size_t k = 1; k < torques.size(); ++k) {
    EXPECT_TRUE(std::isfinite(torques[k]));
    largest_step = std::max(largest_step, std::abs(torques[k] - torques[k - 1]));
  }
  EXPECT_GT(*hi - *lo, 10.0) << "the handover should change the torque for this test to mean anything";
  EXPECT_LE(largest_step, 2.0 * in.dt_s / ramp_s * (*hi - *lo));
  return o;
}

TEST(ControllerActivities, HotSwapToAModelWithoutTheCurrentActivityMovesToTheOneItHoldsSmoothly) {
  const auto full = std::make_unique<ControllerModel>(test::make_controller_model());
  const auto walking_only =
      std::make_unique<ControllerModel>(compile_controller_model(holding(true, false), 75.0));
  Controller c(*full);
  SimpleWalker walker;
  ControllerOutputs o;
  const ControllerInputs sit_request = standing(walker, ModeRequest::kSitStand);
  for (int k = 0; k < 200; ++k) c.step(standing(walker, ModeRequest::kWalk), o);
  for (int k = 0; k < 600; ++k) c.step(sit_request, o);
  ASSERT_EQ(o.activity, ActivityMode::kSitStand);
  ASSERT_EQ(c.offer_model(*walking_only), OfferStatus::kAccepted);
  o = ramp_to_offered(c, sit_request, walking_only->device.model_ramp_time_s);
  // The new model cannot sit-stand: the leg walks (stance, loaded) and says the request stands
  // refused; the model it runs is the offered one.
  EXPECT_EQ(o.activity, ActivityMode::kWalk);
  EXPECT_EQ(o.joints[0].mode, JointMode::kStance);
  EXPECT_TRUE(has(o, StatusFlag::kActivityUnavailable));
  EXPECT_FALSE(has(o, StatusFlag::kModelRamping));
  EXPECT_FALSE(c.active_model().activities.sit_stand);

  // And the other way: walking, offered a sit-stand-only model.
  const auto sit_only =
      std::make_unique<ControllerModel>(compile_controller_model(holding(false, true), 75.0));
  Controller w(*full);
  const ControllerInputs walk_request = standing(walker, ModeRequest::kWalk);
  for (int k = 0; k < 200; ++k) w.step(walk_request, o);
  ASSERT_EQ(o.activity, ActivityMode::kWalk);
  ASSERT_EQ(w.offer_model(*sit_only), OfferStatus::kAccepted);
  o = ramp_to_offered(w, walk_request, sit_only->device.model_ramp_time_s);
  EXPECT_EQ(o.activity, ActivityMode::kSitStand);
  EXPECT_EQ(o.joints[0].mode, JointMode::kSitStand);
  EXPECT_TRUE(has(o, StatusFlag::kActivityUnavailable));
}

TEST(ControllerActivities, BinaryModelCarriesTheActivitiesAndOnlyTheirPieces) {
  for (const auto& [walking, sit_stand] : {std::pair{true, false}, std::pair{false, true}}) {
    const auto source = std::make_unique<ControllerModel>(
        compile_controller_model(holding(walking, sit_stand), 75.0));
    const std::vector<std::uint8_t> bytes = encode_model(*source);
    // Decoding into a model that held both activities leaves nothing of the absent one.
    auto decoded = std::make_unique<ControllerModel>(test::make_controller_model());
    const DecodeResult r = decode_model(bytes, *decoded);
    ASSERT_TRUE(r.ok()) << describe(r.status) << " " << describe(r.issue);
    EXPECT_EQ(decoded->activities, source->activities);
    EXPECT_EQ(decoded->stance[0].speeds_mps.count, walking ? 3 : 0);
    EXPECT_EQ(decoded->swing[0].weights.count, walking ? source->swing[0].weights.count : 0);
    EXPECT_EQ(decoded->sit_stand[0].stiffness.count, sit_stand ? source->sit_stand[0].stiffness.count : 0);
    // Smaller than the full model's file by the absent pieces.
    EXPECT_LT(bytes.size(), encode_model(test::make_controller_model()).size());
  }
}

}  // namespace
}  // namespace legtune::control
