// Controller faults through the leg's shared library (liblegtune_controller.so, the C ABI): NaN and
// Inf inputs, stuck and dropped sensors, a load-cell dropout, phase jumps, tick jitter and corrupt
// packages offered for hot reload. Outputs stay finite and within the device limits, a faulty
// input puts its joint in safe mode in the same tick, and a refused package leaves the running
// model running: the library's outputs stay bit for bit those of an in-process Controller that
// was never offered anything.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <thread>

#include "legtune/control/controller.hpp"
#include "legtune/control/controller_io.hpp"
#include "legtune/control/model_binary.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/units.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune_controller.h"
#include "support/temp_dir.hpp"
#include "support/test_models.hpp"
#include "unit/control/simple_walker.hpp"

namespace legtune {
namespace {

namespace fs = std::filesystem;
using control::ControllerInputs;
using control::JointMode;
using control::StatusFlag;
using test::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

LegtuneInputs to_abi(const ControllerInputs& in) {
  LegtuneInputs a{};
  a.knee_angle_deg = rad_to_deg(in.knee_angle_rad);
  a.ankle_angle_deg = rad_to_deg(in.ankle_angle_rad);
  a.knee_velocity_deg_s = rad_to_deg(in.knee_velocity_rad_s);
  a.ankle_velocity_deg_s = rad_to_deg(in.ankle_velocity_rad_s);
  a.thigh_angle_deg = rad_to_deg(in.thigh_angle_rad);
  a.thigh_velocity_deg_s = rad_to_deg(in.thigh_velocity_rad_s);
  a.load_N = in.load_N;
  a.speed_mps = in.speed_mps;
  a.incline_deg = in.incline_deg;
  a.dt_s = in.dt_s;
  a.mode_request = static_cast<int32_t>(in.mode_request);
  return a;
}

/// The library loaded with a package of the hand-built test model (80 kg), plus the limits.
struct Leg {
  TempDir dir;
  fs::path pkg = dir / "pkg";
  std::unique_ptr<control::ControllerModel> model;
  test::SimpleWalker walker;
  double t = 0.0;
  Leg() {
    model = std::make_unique<control::ControllerModel>(test::make_controller_model());
    model->user_mass_kg = 80.0;
    package::write_controller_package(pkg, *model, {}, false);
    EXPECT_EQ(legtune_load_model(pkg.c_str()), LEGTUNE_OK) << legtune_last_error();
  }
  ~Leg() { legtune_terminate(); }
  LegtuneOutputs step(const LegtuneInputs& in) {
    LegtuneOutputs out{};
    legtune_step(&in, &out);
    t += std::isfinite(in.dt_s) && in.dt_s > 0 && in.dt_s < 1 ? in.dt_s : 0.005;
    return out;
  }
  LegtuneOutputs walk() { return step(to_abi(walker.at(t))); }
  void walk_for(double seconds) {
    while (t < seconds) walk();
  }
  /// Finite and within the device limits, for both joints.
  void expect_bounded(const LegtuneOutputs& o, const std::string& what) const {
    const double k[2] = {o.knee_stiffness_Nm_per_rad, o.ankle_stiffness_Nm_per_rad};
    const double b[2] = {o.knee_damping_Nms_per_rad, o.ankle_damping_Nms_per_rad};
    const double tau[2] = {o.knee_torque_Nm, o.ankle_torque_Nm};
    const double eq[2] = {o.knee_equilibrium_deg, o.ankle_equilibrium_deg};
    for (std::size_t j = 0; j < 2; ++j) {
      const control::JointLimits& lim = model->device.joints[j];
      ASSERT_TRUE(std::isfinite(k[j]) && std::isfinite(b[j]) && std::isfinite(tau[j]) &&
                  std::isfinite(eq[j]))
          << what;
      EXPECT_LE(std::abs(tau[j]), lim.torque_limit_Nm) << what;
      EXPECT_GE(k[j], 0.0) << what;
      EXPECT_LE(k[j], lim.stiffness_limit_Nm_per_rad) << what;
      EXPECT_GE(b[j], 0.0) << what;
      EXPECT_LE(b[j], lim.damping_limit_Nms_per_rad) << what;
    }
    EXPECT_TRUE(std::isfinite(o.phase) && o.phase >= 0.0 && o.phase <= 1.0) << what;
  }
};

bool has(const LegtuneOutputs& o, StatusFlag f) {
  return (static_cast<std::uint32_t>(o.status_flags) & control::bit(f)) != 0;
}

TEST(AbiFaults, TwentyThousandFuzzedTicksGiveFiniteBoundedOutputs) {
  Leg leg;
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double specials[] = {kNaN, kInf, -kInf, 1e300, -1e300, 1e6, -1e6, 0.0};
  double max_torque = 0.0;
  LegtuneInputs held = to_abi(leg.walker.at(0));
  for (int k = 0; k < 20000; ++k) {
    LegtuneInputs in = to_abi(leg.walker.at(leg.t));
    double* fields[] = {&in.knee_angle_deg,   &in.ankle_angle_deg,      &in.knee_velocity_deg_s,
                        &in.ankle_velocity_deg_s, &in.thigh_angle_deg, &in.thigh_velocity_deg_s,
                        &in.load_N,           &in.speed_mps,            &in.incline_deg,
                        &in.dt_s};
    const double* held_fields[] = {&held.knee_angle_deg,   &held.ankle_angle_deg,
                                   &held.knee_velocity_deg_s, &held.ankle_velocity_deg_s,
                                   &held.thigh_angle_deg,  &held.thigh_velocity_deg_s,
                                   &held.load_N,           &held.speed_mps,
                                   &held.incline_deg,      &held.dt_s};
    for (std::size_t i = 0; i < 10; ++i) {
      const double r = u(rng);
      if (r < 0.01) *fields[i] = specials[static_cast<std::size_t>(u(rng) * 8)];
      else if (r < 0.03) *fields[i] = *held_fields[i];            // stuck sensor
      else if (r < 0.04) *fields[i] *= 1.0 + 5.0 * u(rng);        // wild but finite
      else if (r < 0.045) *fields[i] = 0.0;                        // dropped sensor reads 0
    }
    if (u(rng) < 0.001) in.mode_request = static_cast<int32_t>(u(rng) * 5) - 1;
    if (u(rng) < 0.3) held = in;
    const LegtuneOutputs o = leg.step(in);
    leg.expect_bounded(o, "tick " + std::to_string(k));
    if (::testing::Test::HasFatalFailure()) return;
    max_torque = std::max({max_torque, std::abs(o.knee_torque_Nm), std::abs(o.ankle_torque_Nm)});
    if (!std::isfinite(in.knee_angle_deg) || !std::isfinite(in.knee_velocity_deg_s)) {
      EXPECT_EQ(o.knee_mode, static_cast<int32_t>(JointMode::kSafe)) << "tick " << k;
    }
    if (!std::isfinite(in.ankle_angle_deg) || !std::isfinite(in.ankle_velocity_deg_s)) {
      EXPECT_EQ(o.ankle_mode, static_cast<int32_t>(JointMode::kSafe)) << "tick " << k;
    }
  }
  std::printf("[ abi fuzz ] 20000 ticks, largest |torque| %.2f N*m (limits %.0f / %.0f N*m)\n",
              max_torque, leg.model->device.joints[0].torque_limit_Nm,
              leg.model->device.joints[1].torque_limit_Nm);
}

TEST(AbiFaults, LoadCellDropoutIsSafeWithinOneTick) {
  Leg leg;
  leg.walk_for(4 * leg.walker.period_s);
  // Mid-stance, the load cell fails: NaN, then it reads nothing (0 N) while the user stands on it.
  while (leg.walker.phase(leg.t) > 0.2) leg.walk();
  LegtuneInputs in = to_abi(leg.walker.at(leg.t));
  in.load_N = kNaN;
  const LegtuneOutputs bad = leg.step(in);
  EXPECT_EQ(bad.knee_mode, static_cast<int32_t>(JointMode::kSafe));
  EXPECT_EQ(bad.ankle_mode, static_cast<int32_t>(JointMode::kSafe));
  EXPECT_TRUE(has(bad, StatusFlag::kSharedInputInvalid));
  leg.expect_bounded(bad, "NaN load");
  for (int k = 0; k < 400; ++k) {
    LegtuneInputs zero = to_abi(leg.walker.at(leg.t));
    zero.load_N = 0.0;
    leg.expect_bounded(leg.step(zero), "load 0, tick " + std::to_string(k));
  }
  for (int k = 0; k < 40; ++k) {
    LegtuneInputs neg = to_abi(leg.walker.at(leg.t));
    neg.load_N = -1e5;  // a wired-backwards or saturated cell: out of range
    const LegtuneOutputs o = leg.step(neg);
    leg.expect_bounded(o, "negative load");
    EXPECT_EQ(o.knee_mode, static_cast<int32_t>(JointMode::kSafe));
  }
}

TEST(AbiFaults, PhaseJumpsAndTickJitterStayBounded) {
  Leg leg;
  leg.walk_for(3 * leg.walker.period_s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(0.001, 0.02), jump(-0.6, 0.6);
  for (int k = 0; k < 3000; ++k) {
    ControllerInputs in = leg.walker.at(leg.t);
    in.dt_s = jitter(rng);                            // 50 Hz to 1 kHz, every tick different
    if (k % 97 == 0) in.thigh_angle_rad += jump(rng);  // the thigh sensor jumps (phase jump)
    if (k % 331 == 0) leg.t += 0.4 * leg.walker.period_s;  // the gait itself skips ahead
    leg.expect_bounded(leg.step(to_abi(in)), "tick " + std::to_string(k));
    if (::testing::Test::HasFatalFailure()) return;
  }
  // A tick arriving after the stale timeout: both joints safe in that very tick.
  ControllerInputs late = leg.walker.at(leg.t);
  late.dt_s = 2 * leg.model->device.stale_input_timeout_s;
  const LegtuneOutputs o = leg.step(to_abi(late));
  EXPECT_TRUE(has(o, StatusFlag::kInputStale));
  EXPECT_EQ(o.knee_mode, static_cast<int32_t>(JointMode::kSafe));
  EXPECT_EQ(o.ankle_mode, static_cast<int32_t>(JointMode::kSafe));
}

/// A hot reload during back-to-back exports: the library reads model.bin and manifest.json of
/// one export, never one of each (which it refused as a manifest of another model).
TEST(AbiFaults, HotReloadDuringBackToBackExportsNeverSeesTwoExportsMixed) {
  Leg leg;
  std::atomic<bool> done{false};
  std::atomic<int> exports{0};
  std::thread writer([&] {
    control::ControllerModel m = *leg.model;
    for (int i = 0; i < 2000 && !done; ++i) {
      m.user_mass_kg = i % 2 == 0 ? 90.0 : 80.0;
      package::write_controller_package(leg.pkg, m, {}, false);
      ++exports;
    }
  });
  int loads = 0, refused = 0, busy = 0;
  std::string first_error;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (exports < 300 && loads < 1000000 && std::chrono::steady_clock::now() < until) {
    const int32_t status = legtune_load_model(leg.pkg.c_str());
    for (int i = 0; i < 5; ++i) leg.walk();  // the running model keeps running between reloads
    ++loads;
    if (status == LEGTUNE_ERROR_BUSY) ++busy;
    else if (status != LEGTUNE_OK && refused++ == 0) first_error = legtune_last_error();
  }
  done = true;
  writer.join();
  EXPECT_GE(exports.load(), 20);
  EXPECT_EQ(refused, 0) << refused << " of " << loads << " reloads refused (" << busy
                        << " busy), first: " << first_error;
}

TEST(AbiFaults, CorruptPackagesOfferedForHotReloadAreRefusedAndTheModelKeepsRunning) {
  Leg leg;
  control::Controller reference(*leg.model);  // same model, never offered anything
  // Equal status flags include kModelRamping: a refused offer never starts a ramp.
  int mismatches = 0;
  auto both = [&](const ControllerInputs& si, const std::string& what) {
    const LegtuneInputs in = to_abi(si);
    control::ControllerOutputs r;
    reference.step(control::inputs_from_degrees(in, si.mode_request), r);
    const LegtuneOutputs o = leg.step(in);
    const bool same = o.knee_torque_Nm == r.joints[0].torque_Nm &&
                      o.ankle_torque_Nm == r.joints[1].torque_Nm &&
                      o.knee_stiffness_Nm_per_rad == r.joints[0].stiffness_Nm_per_rad &&
                      o.ankle_damping_Nms_per_rad == r.joints[1].damping_Nms_per_rad &&
                      o.status_flags == static_cast<int32_t>(r.status_flags);
    if (!same && mismatches++ == 0) ADD_FAILURE() << "outputs differ from the reference: " << what;
  };
  // What a damaged or hostile package can look like.
  const fs::path bad = leg.dir / "bad";
  const std::string bin = read_file(leg.pkg / package::kPackageModelFile);
  const std::string manifest = read_file(leg.pkg / package::kPackageManifestFile);
  struct Offer {
    std::string what;
    std::function<void()> make;
    int32_t status;
  };
  auto package = [&](const std::string& b, const std::string& m) {
    fs::remove_all(bad);
    fs::create_directories(bad);
    write_file_atomically(bad / package::kPackageModelFile, b);
    if (!m.empty()) write_file_atomically(bad / package::kPackageManifestFile, m);
  };
  std::string flipped = bin, reserved = bin, truncated = bin.substr(0, bin.size() - 8);
  flipped[bin.size() / 2] = static_cast<char>(flipped[bin.size() / 2] ^ 0x20);
  reserved[18] = static_cast<char>(reserved[18] ^ 0x01);
  std::string heavy = manifest;
  heavy.replace(heavy.find("\"user_mass_kg\": 80.0"), 20, "\"user_mass_kg\": 9999.0");
  const std::vector<Offer> offers = {
      {"flipped payload byte", [&] { package(flipped, manifest); }, LEGTUNE_ERROR_CORRUPT},
      {"flipped reserved header byte", [&] { package(reserved, manifest); }, LEGTUNE_ERROR_CORRUPT},
      {"truncated model.bin", [&] { package(truncated, manifest); }, LEGTUNE_ERROR_CORRUPT},
      {"manifest promising 9999 kg", [&] { package(bin, heavy); }, LEGTUNE_ERROR_CORRUPT},
      {"no manifest", [&] { package(bin, ""); }, LEGTUNE_ERROR_CORRUPT},
      {"deep JSON manifest",
       [&] { package(bin, std::string(100000, '[') + std::string(100000, ']')); },
       LEGTUNE_ERROR_CORRUPT},
      {"model.bin is a FIFO",
       [&] {
         fs::remove_all(bad);
         fs::create_directories(bad);
         ::mkfifo((bad / package::kPackageModelFile).c_str(), 0600);
       },
       LEGTUNE_ERROR_READ},
  };
  for (int k = 0; k < 600; ++k) both(leg.walker.at(leg.t), "warm-up tick " + std::to_string(k));
  for (const Offer& offer : offers) {
    offer.make();
    EXPECT_EQ(legtune_load_model(bad.c_str()), offer.status) << offer.what;
    EXPECT_NE(std::string(legtune_last_error()), "") << offer.what;
    for (int k = 0; k < 100; ++k) both(leg.walker.at(leg.t), offer.what);
  }
  EXPECT_EQ(mismatches, 0);
  // The good package still loads (and then ramps to it: the flag shows).
  EXPECT_EQ(legtune_load_model(leg.pkg.c_str()), LEGTUNE_OK) << legtune_last_error();
  EXPECT_TRUE(has(leg.walk(), StatusFlag::kModelRamping));
}

bool same_outputs(const LegtuneOutputs& a, const LegtuneOutputs& b) {
  return a.knee_stiffness_Nm_per_rad == b.knee_stiffness_Nm_per_rad &&
         a.knee_damping_Nms_per_rad == b.knee_damping_Nms_per_rad &&
         a.knee_equilibrium_deg == b.knee_equilibrium_deg && a.knee_torque_Nm == b.knee_torque_Nm &&
         a.ankle_stiffness_Nm_per_rad == b.ankle_stiffness_Nm_per_rad &&
         a.ankle_damping_Nms_per_rad == b.ankle_damping_Nms_per_rad &&
         a.ankle_equilibrium_deg == b.ankle_equilibrium_deg &&
         a.ankle_torque_Nm == b.ankle_torque_Nm && a.phase == b.phase &&
         a.knee_mode == b.knee_mode && a.ankle_mode == b.ankle_mode &&
         a.status_flags == b.status_flags;
}

TEST(AbiFaults, RestoredStateContinuesAsTheControllerDidFromTheCheckpointBitForBit) {
  // The answer: the controller's own continuation from the checkpoint, recorded the first time.
  Leg leg;
  EXPECT_EQ(legtune_restore_state(), LEGTUNE_ERROR_NO_STATE);  // nothing saved since the load
  leg.walk_for(2.3);  // mid-stride, past the ramp in, the phase portrait learned
  ASSERT_EQ(legtune_save_state(), LEGTUNE_OK);
  const double t0 = leg.t;
  const auto walk_record = [&] {
    std::vector<LegtuneOutputs> out;
    leg.t = t0;
    while (leg.t < t0 + 2.0) out.push_back(leg.walk());
    return out;
  };
  const std::vector<LegtuneOutputs> first = walk_record();
  leg.walk_for(leg.t + 1.3);  // the controller moves on (another phase, other timers)
  ASSERT_EQ(legtune_restore_state(), LEGTUNE_OK);
  const std::vector<LegtuneOutputs> again = walk_record();
  ASSERT_EQ(first.size(), again.size());
  bool swung = false;
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_TRUE(same_outputs(first[i], again[i])) << "tick " << i;
    swung = swung || first[i].knee_mode == LEGTUNE_MODE_SWING;
  }
  EXPECT_TRUE(swung);
  // A load discards the checkpoint; without a model there is nothing to save.
  ASSERT_EQ(legtune_load_model(leg.pkg.c_str()), LEGTUNE_OK) << legtune_last_error();
  EXPECT_EQ(legtune_restore_state(), LEGTUNE_ERROR_NO_STATE);
  legtune_terminate();
  EXPECT_EQ(legtune_save_state(), LEGTUNE_ERROR_NO_MODEL);
}

TEST(AbiFaults, ResetRepeatsAFreshlyLoadedControllerBitForBit) {
  // The answer to compare with is a fresh load of the same package (terminate, load), walked
  // through the same inputs; legtune_reset after 3 s of walking must give the same outputs.
  Leg leg;
  const auto walk_record = [&](double seconds) {
    std::vector<LegtuneOutputs> out;
    leg.t = 0.0;
    while (leg.t < seconds) out.push_back(leg.walk());
    return out;
  };
  const std::vector<LegtuneOutputs> fresh = walk_record(3.0);
  legtune_terminate();
  ASSERT_EQ(legtune_load_model(leg.pkg.c_str()), LEGTUNE_OK) << legtune_last_error();
  const std::vector<LegtuneOutputs> reloaded = walk_record(3.0);
  legtune_reset();
  const std::vector<LegtuneOutputs> reset = walk_record(3.0);
  ASSERT_EQ(fresh.size(), reset.size());
  ASSERT_GT(fresh.size(), 500u);
  bool swung = false;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    EXPECT_TRUE(same_outputs(fresh[i], reloaded[i])) << "tick " << i;
    EXPECT_TRUE(same_outputs(fresh[i], reset[i])) << "tick " << i;
    swung = swung || fresh[i].knee_mode == LEGTUNE_MODE_SWING;
  }
  EXPECT_TRUE(swung);  // the walk reached swing: the reset cleared a controller in use
}

}  // namespace
}  // namespace legtune
