// The device model against independent answers: the figures of devices/open_source_leg.xml
// computed by hand (parallel-axis sums, reflection through the transmission), and the passive
// leg against the analytic compound pendulum.
#include <gtest/gtest.h>

#include <boost/math/special_functions/ellint_1.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "legtune/core/error.hpp"
#include "legtune/sim/virtual_leg.hpp"

namespace legtune::sim {
namespace {

// The documented figures (docs/simulation.md), typed here from the sources, not from the loader:
// mass (kg), COM in the shank frame (x forward, z up, m, from the knee axis), inertia about the
// sagittal axis through the COM (kg·m²).
struct Part {
  double mass, x, z, inertia;
};
const std::vector<Part> kBelowKnee = {
    {2.2455, 0.0, -0.059, 0.0056},          // knee assembly: COM 0.059 below the knee axis
    {0.063, 0.0, -0.2, 0.00047},            // pylon
    {1.739, 0.0, -0.408 + 0.045, 0.0043},   // ankle assembly: COM 0.045 above the ankle axis
    {0.291, 0.05, -0.408 - 0.03, 0.00134},  // foot
};
constexpr double kGravity = 9.81;
constexpr double kArmature = 0.12e-3 * 41.5 * 41.5;  // rotor inertia × ratio²
constexpr double kJointDamping = 0.16e-3 * 41.5 * 41.5;

struct Pendulum {
  double mass = 0.0, com_x = 0.0, com_z = 0.0, inertia = 0.0;  // inertia about the knee axis
  double d() const { return std::hypot(com_x, com_z); }
  /// The knee angle minus the thigh angle at which the COM hangs below the axis (MuJoCo's
  /// rotation about +y turns (x, z) into (x cos a + z sin a, −x sin a + z cos a)).
  double rest_offset() const { return std::atan2(-com_x, com_z) + std::numbers::pi; }
};

Pendulum hand_pendulum() {
  Pendulum p;
  for (const Part& part : kBelowKnee) {
    p.mass += part.mass;
    p.com_x += part.mass * part.x;
    p.com_z += part.mass * part.z;
    p.inertia += part.inertia + part.mass * (part.x * part.x + part.z * part.z);
  }
  p.com_x /= p.mass;
  p.com_z /= p.mass;
  p.inertia += kArmature;
  return p;
}

double wrapped(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

TEST(LegPlant, ReadsTheDocumentedFiguresAndReflectsTheRotorThroughTheTransmission) {
  const LegPlant plant = LegPlant::open_source_leg();
  const DeviceFigures& f = plant.figures();
  EXPECT_EQ(f.name, "open_source_leg");
  // docs/simulation.md: armature = rotor inertia × ratio² ≈ 0.207 kg·m², damping ≈ 0.276 N·m·s/rad.
  EXPECT_NEAR(f.drive[0].armature_kgm2(), 0.207, 0.001);
  EXPECT_NEAR(f.drive[0].damping_Nms_per_rad(), 0.276, 0.001);
  EXPECT_DOUBLE_EQ(f.drive[0].peak_torque_Nm, 145.0);
  EXPECT_DOUBLE_EQ(f.drive[0].peak_speed_rad_s, 6.13);
  EXPECT_NEAR(f.knee_to_ankle_m, 0.408, 1e-12);
  EXPECT_NEAR(f.shank_foot_mass_kg, 2.2455 + 0.063 + 1.739 + 0.291, 1e-9);
  EXPECT_NEAR(f.knee_range_rad[1], 120.0 * std::numbers::pi / 180.0, 1e-4);
  EXPECT_NEAR(f.ankle_range_rad[0], -30.0 * std::numbers::pi / 180.0, 1e-4);
  // MuJoCo's mass matrix at rest against the hand-computed parallel-axis sum.
  EXPECT_NEAR(f.knee_link_inertia_kgm2, hand_pendulum().inertia - kArmature, 1e-9);
  // About the knee with the rotor: the ≈ 0.52 kg·m² a swing gain is chosen against.
  EXPECT_NEAR(f.knee_link_inertia_kgm2 + f.drive[0].armature_kgm2(), 0.52, 0.01);
}

TEST(LegPlant, MalformedDeviceFilesAreRefusedWithTheReason) {
  EXPECT_THROW(LegPlant::from_mjcf("<mujoco><worldbody/></mujoco>", "empty.xml"), Error);
  EXPECT_THROW(LegPlant::from_mjcf("not xml", "junk.xml"), Error);
  std::string no_ratio = open_source_leg_mjcf();
  const auto at = no_ratio.find("knee_transmission_ratio");
  no_ratio.replace(at, 7, "kneeXXX");
  try {
    LegPlant::from_mjcf(no_ratio, "edited.xml");
    FAIL() << "a device file without the knee's transmission ratio was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("knee_transmission_ratio"), std::string::npos) << e.what();
  }
}

/// Periods between upward crossings of the rest angle (linear interpolation between steps).
std::vector<double> periods(const std::vector<PassiveSample>& x, double thigh, double rest) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double a = wrapped(x[i - 1].knee_rad - thigh - rest);
    const double b = wrapped(x[i].knee_rad - thigh - rest);
    if (a < 0.0 && b >= 0.0) {
      crossings.push_back(x[i - 1].time_s + (x[i].time_s - x[i - 1].time_s) * (-a) / (b - a));
    }
  }
  std::vector<double> out;
  for (std::size_t i = 1; i < crossings.size(); ++i) out.push_back(crossings[i] - crossings[i - 1]);
  return out;
}

TEST(PassiveLeg, PeriodIsTheAnalyticCompoundPendulumsWithinAThousandth) {
  const Pendulum p = hand_pendulum();
  const double thigh = 0.7, amplitude = 0.3;  // the thigh flexed 40°: the shank hangs mid-range
  PassiveSettings s;
  s.thigh_rad = thigh;
  s.knee_rad = thigh + p.rest_offset() + amplitude;
  s.duration_s = 12.0;
  s.joint_damping = false;
  const std::vector<PassiveSample> x = passive_swing(LegPlant::open_source_leg(), s);
  const std::vector<double> T = periods(x, thigh, p.rest_offset());
  ASSERT_GE(T.size(), 5u);
  // T = 4 √(I / (m g d)) K(sin(θ₀/2)), the exact period at amplitude θ₀.
  const double analytic = 4.0 * std::sqrt(p.inertia / (p.mass * kGravity * p.d())) *
                          boost::math::ellint_1(std::sin(amplitude / 2.0));
  double mean = 0.0;
  for (double t : T) mean += t / static_cast<double>(T.size());
  EXPECT_NEAR(mean / analytic, 1.0, 1e-3) << "simulated " << mean << " s, analytic " << analytic;
  // Without the armature the period would be ~25 % shorter: the check sees the reflected rotor.
  const double without_armature = analytic * std::sqrt((p.inertia - kArmature) / p.inertia);
  EXPECT_GT(std::abs(mean - without_armature) / analytic, 0.1);
  for (const PassiveSample& xi : x) EXPECT_NEAR(xi.ankle_rad, 0.0, 1e-4);  // a rigid ankle
}

TEST(PassiveLeg, EnergyIsConservedWithoutDampingAndDecaysAtTheReflectedDampingsRate) {
  const Pendulum p = hand_pendulum();
  const double thigh = 0.7, amplitude = 0.3;
  PassiveSettings s;
  s.thigh_rad = thigh;
  s.knee_rad = thigh + p.rest_offset() + amplitude;
  s.duration_s = 20.0;
  s.joint_damping = false;
  const auto energy = [&](const PassiveSample& xi) {  // by hand: ½Iω² + mgd(1 − cos θ)
    const double angle = wrapped(xi.knee_rad - thigh - p.rest_offset());
    return 0.5 * p.inertia * xi.knee_rad_s * xi.knee_rad_s +
           p.mass * kGravity * p.d() * (1.0 - std::cos(angle));
  };
  const std::vector<PassiveSample> x = passive_swing(LegPlant::open_source_leg(), s);
  const double e0 = energy(x.front());
  double worst = 0.0;
  for (const PassiveSample& xi : x) worst = std::max(worst, std::abs(energy(xi) - e0) / e0);
  // Semi-implicit Euler keeps a shadow energy: the oscillation is O(ω·dt) ≈ 0.4 %, no drift.
  EXPECT_LT(worst, 5e-3);
  EXPECT_LT(std::abs(energy(x.back()) - e0) / e0, 5e-3);
  // MuJoCo's own energy (kinetic with the armature + potential) agrees.
  double mj_worst = 0.0;
  for (const PassiveSample& xi : x)
    mj_worst = std::max(mj_worst, std::abs(xi.energy_J - x.front().energy_J) / e0);
  EXPECT_LT(mj_worst, 5e-3);

  // With the reflected motor damping b the swing decays as exp(−b t / 2I).
  s.joint_damping = true;
  s.duration_s = 8.0;
  const std::vector<PassiveSample> d = passive_swing(LegPlant::open_source_leg(), s);
  std::vector<std::pair<double, double>> peaks;  // (time, amplitude) of each swing's extreme
  for (std::size_t i = 1; i + 1 < d.size(); ++i) {
    const double a = wrapped(d[i].knee_rad - thigh - p.rest_offset());
    const double before = wrapped(d[i - 1].knee_rad - thigh - p.rest_offset());
    const double after = wrapped(d[i + 1].knee_rad - thigh - p.rest_offset());
    if (a > before && a >= after && a > 0.0) peaks.emplace_back(d[i].time_s, a);
  }
  ASSERT_GE(peaks.size(), 4u);
  const double rate = std::log(peaks.front().second / peaks.back().second) /
                      (peaks.back().first - peaks.front().first);
  EXPECT_NEAR(rate / (kJointDamping / (2.0 * p.inertia)), 1.0, 0.03);
}

}  // namespace
}  // namespace legtune::sim
