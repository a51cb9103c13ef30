#include "legtune/sim/virtual_leg.hpp"

#include <algorithm>
#include <cmath>

#include "engine.hpp"
#include "leg_library.hpp"
#include "legtune/core/units.hpp"
#include "legtune/package/controller_package.hpp"

namespace legtune::sim {

namespace {

/// Strides walked open loop before a bench, as the closed-loop replay does: the phase estimator
/// learns its offset in the first stride, its scale and shape in the next ones.
constexpr int kWarmupStrides = 3;
constexpr double kControlPeriodS = 0.005;
/// The knee "reaches its extension stop" within this of it (MuJoCo's stop is soft).
constexpr double kStopMarginRad = deg_to_rad(0.5);
/// A contact is a scuff if the foot had left the ground (both points this high) and the contact
/// comes before the last tenth of the swing (where it is the heel strike).
constexpr double kOffGroundM = 0.005;
constexpr double kScuffN = 5.0;
constexpr double kToeOffClearanceM = 0.002;
/// A realized swing peak further than this from the reference is flagged.
constexpr double kPeakToleranceDeg = 5.0;
constexpr double kTerminalImpactRadS = 1.0;
constexpr double kPlus20 = 1.2;

double tick_start(double t) {
  return std::ceil(t / kControlPeriodS - 1e-9) * kControlPeriodS;
}

/// Torque, speed and controller flags common to both benches.
void common_flags(const std::vector<StepSample>& samples, const DeviceFigures& device,
                  Flags& flags) {
  for (const StepSample& x : samples) {
    if (x.knee_torque_saturated || x.ankle_torque_saturated) flags.raise("torque_limit_reached");
    if (std::abs(x.knee_rad_s) > device.drive[0].peak_speed_rad_s ||
        std::abs(x.ankle_rad_s) > device.drive[1].peak_speed_rad_s)
      flags.raise("actuator_speed_exceeded");
    if (x.outputs.status_flags & LEGTUNE_STATUS_FAULT_MASK) flags.raise("controller_fault");
    if (x.outputs.status_flags & (LEGTUNE_STATUS_KNEE_SAFE | LEGTUNE_STATUS_ANKLE_SAFE))
      flags.raise("safe_mode");
  }
}

TraceRow trace_row(const StepSample& x) {
  TraceRow r;
  r.time_s = x.time_s;
  r.thigh_angle_deg = rad_to_deg(x.thigh_rad);
  r.knee_angle_deg = rad_to_deg(x.knee_rad);
  r.ankle_angle_deg = rad_to_deg(x.ankle_rad);
  r.knee_torque_Nm = x.knee_torque_Nm;
  r.ankle_torque_Nm = x.ankle_torque_Nm;
  r.toe_height_m = x.toe_height_m;
  r.heel_height_m = x.heel_height_m;
  r.phase = x.outputs.phase;
  r.mode = x.outputs.knee_mode;
  r.true_phase = x.true_phase;
  r.load_N = x.inputs.load_N;
  r.knee_stiffness_Nm_per_rad = x.outputs.knee_stiffness_Nm_per_rad;
  r.knee_damping_Nms_per_rad = x.outputs.knee_damping_Nms_per_rad;
  return r;
}

void torque_limits(const control::ControllerModel& model, const DeviceFigures& device,
                   RunSpec& spec) {
  for (int j = 0; j < 2; ++j) {
    spec.torque_limit_Nm[j] =
        std::min(model.device.joints[j].torque_limit_Nm, device.drive[j].peak_torque_Nm);
  }
}

/// Toe clearance, scuffs and the terminal impact of a swing run.
void swing_ground_and_stop(const std::vector<StepSample>& x, std::size_t peak,
                           const DeviceFigures& device, SwingResult& r) {
  r.min_toe_clearance_m = x[peak].toe_height_m;
  for (std::size_t i = peak; i < x.size(); ++i)
    r.min_toe_clearance_m = std::min(r.min_toe_clearance_m, x[i].toe_height_m);
  const double cutoff = x.back().time_s - 0.1 * (x.back().time_s - x.front().time_s);
  bool left_ground = false, touching = false;
  const double stop = device.knee_range_rad[0] + kStopMarginRad;
  for (std::size_t i = 0; i < x.size(); ++i) {
    left_ground = left_ground || std::min(x[i].toe_height_m, x[i].heel_height_m) > kOffGroundM;
    const bool contact = x[i].contact_N > kScuffN;
    if (contact && !touching && left_ground && x[i].time_s < cutoff) ++r.scuffs;
    touching = contact;
    if (i > 0 && x[i - 1].knee_rad > stop && x[i].knee_rad <= stop) {
      r.knee_extension_impact_speed_rad_s =
          std::max(r.knee_extension_impact_speed_rad_s, -x[i - 1].knee_rad_s);
    }
  }
}

SwingResult swing_metrics(const std::vector<StepSample>& x, const TaskStride& st,
                          const control::ControllerModel& model, const DeviceFigures& device,
                          std::vector<TraceRow>* trace) {
  SwingResult r;
  const auto reference = [&](int j, double s) {
    return evaluate_swing(view(model.swing[j]), s, st.task.speed_mps, st.task.incline_deg);
  };
  std::size_t peak = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i].knee_rad > x[peak].knee_rad) peak = i;
    r.peak_knee_torque_Nm = std::max(r.peak_knee_torque_Nm, std::abs(x[i].knee_torque_Nm));
    r.peak_ankle_torque_Nm = std::max(r.peak_ankle_torque_Nm, std::abs(x[i].ankle_torque_Nm));
    r.peak_knee_speed_rad_s = std::max(r.peak_knee_speed_rad_s, std::abs(x[i].knee_rad_s));
    r.peak_ankle_speed_rad_s = std::max(r.peak_ankle_speed_rad_s, std::abs(x[i].ankle_rad_s));
  }
  r.knee_peak_flexion_deg = rad_to_deg(x[peak].knee_rad);
  r.knee_peak_timing_pct = 100.0 * x[peak].true_phase;
  double ref_peak = -1e9, sq_knee = 0.0, sq_ankle = 0.0, ticks = 0.0;
  for (const StepSample& xi : x) {
    if (!xi.tick) continue;
    const double rk = reference(0, xi.true_phase), ra = reference(1, xi.true_phase);
    if (rk > ref_peak) {
      ref_peak = rk;
      r.knee_peak_reference_timing_pct = 100.0 * xi.true_phase;
    }
    sq_knee += (xi.knee_rad - rk) * (xi.knee_rad - rk);
    sq_ankle += (xi.ankle_rad - ra) * (xi.ankle_rad - ra);
    ticks += 1.0;
    r.knee_reference_at_heel_strike_deg = rad_to_deg(rk);
    if (trace) {
      TraceRow row = trace_row(xi);
      row.knee_reference_deg = rad_to_deg(rk);
      row.ankle_reference_deg = rad_to_deg(ra);
      trace->push_back(row);
    }
  }
  r.knee_peak_flexion_reference_deg = rad_to_deg(ref_peak);
  r.knee_rmse_deg = rad_to_deg(std::sqrt(sq_knee / std::max(ticks, 1.0)));
  r.ankle_rmse_deg = rad_to_deg(std::sqrt(sq_ankle / std::max(ticks, 1.0)));
  r.knee_at_heel_strike_deg = rad_to_deg(x.back().knee_rad);
  swing_ground_and_stop(x, peak, device, r);
  common_flags(x, device, r.flags);
  if (std::abs(r.knee_peak_flexion_deg - r.knee_peak_flexion_reference_deg) > kPeakToleranceDeg)
    r.flags.raise("swing_peak_off_reference");
  if (r.knee_extension_impact_speed_rad_s >= kTerminalImpactRadS) r.flags.raise("terminal_impact");
  if (r.scuffs > 0) r.flags.raise("scuff");
  return r;
}

struct LoadingResponse {
  double flexion = 0.0, yield = 0.0;
};

/// Peak knee flexion in the first half of stance and its rise above the heel-strike angle.
LoadingResponse loading_response(const std::vector<StepSample>& x, double toe_off_phase) {
  LoadingResponse lr{x.front().knee_rad, 0.0};
  for (const StepSample& xi : x) {
    if (xi.true_phase > 0.5 * toe_off_phase) break;
    lr.flexion = std::max(lr.flexion, xi.knee_rad);
  }
  lr.yield = lr.flexion - x.front().knee_rad;
  return lr;
}

/// Late stance, peak torques and flags of the stance run at the recorded load.
void stance_late_and_peaks(const std::vector<StepSample>& x, const TaskStride& st,
                           const DeviceFigures& device, StanceResult& r,
                           std::vector<TraceRow>* trace) {
  r.ankle_late_stance_min_deg = 1e9;
  for (const StepSample& xi : x) {
    const double s = xi.true_phase;
    r.peak_knee_torque_Nm = std::max(r.peak_knee_torque_Nm, std::abs(xi.knee_torque_Nm));
    r.peak_ankle_torque_Nm = std::max(r.peak_ankle_torque_Nm, std::abs(xi.ankle_torque_Nm));
    if (s >= 0.5 * st.toe_off_phase)
      r.ankle_late_stance_min_deg = std::min(r.ankle_late_stance_min_deg, rad_to_deg(xi.ankle_rad));
    if (trace && xi.tick) {
      TraceRow row = trace_row(xi);
      row.knee_reference_deg = rad_to_deg(st.knee.value(s));
      row.ankle_reference_deg = rad_to_deg(st.ankle.value(s));
      trace->push_back(row);
    }
  }
  r.knee_at_toe_off_deg = rad_to_deg(x.back().knee_rad);
  common_flags(x, device, r.flags);
}

}  // namespace

void Flags::raise(const std::string& flag) {
  if (std::find(list.begin(), list.end(), flag) == list.end()) list.push_back(flag);
}

VirtualLeg::VirtualLeg(LegPlant plant, std::filesystem::path package)
    : plant_(std::move(plant)),
      package_(std::move(package)),
      model_(package::read_controller_package(package_).model) {}

VirtualLeg::~VirtualLeg() = default;

namespace {

/// The swing run's hip path: the stride's own, or the normative one anchored so that the heel
/// touches the ground at the next heel strike and the toe, moving with the recorded joint angles,
/// just clears it (kToeOffClearanceM) in early swing, at toe-off or where the recorded foot dips
/// lowest in the first third of the swing: a hip that pushed the recorded toe into the ground would
/// stub it, and a toe released exactly at the ground is pressed into it by the contact's softness.
HipPath swing_hip_path(Engine& engine, const TaskStride& st, double s0, double excursion) {
  HipPath hip;
  if (st.hip_height) {
    hip.recorded = &*st.hip_height;
    return hip;
  }
  double toe = 0.0, heel = 0.0;
  engine.pose(st.thigh.value(0.0), st.knee.value(0.0), st.ankle.value(0.0), 0.0, toe, heel);
  hip.z1 = -heel / engine.ground_normal_z();
  engine.pose(st.thigh.value(s0), st.knee.value(s0), st.ankle.value(s0), 0.0, toe, heel);
  hip.z0 = (kToeOffClearanceM - toe) / engine.ground_normal_z();
  hip.s0 = s0;
  hip.s1 = 1.0;
  hip.half_excursion = excursion / 2.0;
  for (int pass = 0; pass < 3; ++pass) {
    double lowest = kToeOffClearanceM,
           weight = 1.0;  // the toe's lowest height and the z0 share of the hip there
    for (int i = 1; i <= 20; ++i) {
      const double s = s0 + (1.0 - s0) / 3.0 * i / 20.0;
      double z[3];
      hip.at(s, z);
      engine.pose(st.thigh.value(s), st.knee.value(s), st.ankle.value(s), z[0], toe, heel);
      if (toe < lowest) {
        lowest = toe;
        weight = 1.0 - (s - s0) / (1.0 - s0);
      }
    }
    if (lowest >= kToeOffClearanceM - 1e-6) break;
    hip.z0 += (kToeOffClearanceM - lowest) / (engine.ground_normal_z() * weight);
  }
  return hip;
}

}  // namespace

SwingResult VirtualLeg::swing(const TaskStride& st, std::vector<TraceRow>* trace) const {
  LoadedLegLibrary leg(package_);
  return swing(st, leg, trace);
}

SwingResult VirtualLeg::swing(const TaskStride& st, LoadedLegLibrary& leg,
                              std::vector<TraceRow>* trace) const {
  Engine engine(plant_, st.task.incline_deg);
  const double T = st.period_s, stride_start = kWarmupStrides * T;
  RunSpec spec;
  spec.stride_start_s = stride_start;
  spec.t_start_s = tick_start(stride_start + st.toe_off_phase * T);
  spec.t_end_s = stride_start + T;
  spec.mass_kg = model_->user_mass_kg;
  spec.contact = true;
  torque_limits(*model_, plant_.figures(), spec);
  spec.hip = swing_hip_path(engine, st, (spec.t_start_s - stride_start) / T,
                            plant_.figures().hip_height_excursion_m);
  warm_up(leg, st, spec.mass_kg, engine.gravity(), tick_start(stride_start), spec.t_start_s);
  const std::vector<StepSample> samples = engine.run(leg, st, spec);
  return swing_metrics(samples, st, *model_, plant_.figures(), trace);
}

namespace {

/// The data's own stance: loading-response flexion and yield, knee at toe-off, late-stance ankle.
void stance_reference(const TaskStride& st, StanceResult& r) {
  double peak = st.knee.value(0.0), ankle_min = 1e9;
  for (int i = 0; i <= 200; ++i) {
    const double s = st.toe_off_phase * i / 200.0;
    if (s <= 0.5 * st.toe_off_phase) peak = std::max(peak, st.knee.value(s));
    if (s >= 0.5 * st.toe_off_phase) ankle_min = std::min(ankle_min, st.ankle.value(s));
  }
  r.knee_loading_flexion_reference_deg = rad_to_deg(peak);
  r.knee_loading_yield_reference_deg = rad_to_deg(peak - st.knee.value(0.0));
  r.knee_at_toe_off_reference_deg = rad_to_deg(st.knee.value(st.toe_off_phase));
  r.ankle_late_stance_min_reference_deg = rad_to_deg(ankle_min);
}

}  // namespace

StanceResult VirtualLeg::stance(const TaskStride& st, std::vector<TraceRow>* trace) const {
  LoadedLegLibrary leg(package_);
  return stance(st, leg, trace);
}

StanceResult VirtualLeg::stance(const TaskStride& st, LoadedLegLibrary& leg,
                                std::vector<TraceRow>* trace) const {
  const double T = st.period_s, stride_start = kWarmupStrides * T;
  RunSpec spec;
  spec.stride_start_s = stride_start;
  spec.t_start_s = tick_start(stride_start);
  spec.t_end_s = stride_start + st.toe_off_phase * T;
  spec.mass_kg = model_->user_mass_kg;
  spec.contact = false;
  spec.external_torques = true;
  torque_limits(*model_, plant_.figures(), spec);
  StanceResult r;
  stance_reference(st, r);
  std::vector<StepSample> samples;
  Engine engine(plant_, st.task.incline_deg);  // each run starts from mj_resetData
  for (const double scale : {1.0, kPlus20}) {
    spec.load_scale = scale;
    // The hip held where the heel touches the ground at heel strike (heights are reported).
    double toe = 0.0, heel = 0.0;
    engine.pose(st.thigh.value(0.0), st.knee.value(0.0), st.ankle.value(0.0), 0.0, toe, heel);
    spec.hip = HipPath{};
    spec.hip.z0 = spec.hip.z1 = -heel / engine.ground_normal_z();
    // At +20 % only the loading response is read: the run stops at mid-stance.
    if (scale != 1.0) spec.t_end_s = stride_start + 0.5 * st.toe_off_phase * T;
    warm_up(leg, st, spec.mass_kg, engine.gravity(), spec.t_start_s, spec.t_start_s);
    samples = engine.run(leg, st, spec);
    const LoadingResponse lr = loading_response(samples, st.toe_off_phase);
    if (scale == 1.0) {
      r.knee_loading_flexion_deg = rad_to_deg(lr.flexion);
      r.knee_loading_yield_deg = rad_to_deg(lr.yield);
      stance_late_and_peaks(samples, st, plant_.figures(), r, trace);
    } else {
      r.knee_loading_flexion_plus20_deg = rad_to_deg(lr.flexion);
      r.knee_loading_yield_plus20_deg = rad_to_deg(lr.yield);
      common_flags(samples, plant_.figures(), r.flags);
    }
  }
  return r;
}

std::vector<PassiveSample> passive_swing(const LegPlant& plant, const PassiveSettings& settings) {
  Engine engine(plant, 0.0);
  std::vector<double> energy;
  const std::vector<StepSample> x =
      engine.passive(settings.thigh_rad, settings.knee_rad, settings.duration_s,
                     settings.joint_damping, settings.lock_ankle, &energy);
  std::vector<PassiveSample> out;
  out.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    out.push_back({x[i].time_s, x[i].knee_rad, x[i].knee_rad_s, x[i].ankle_rad, energy[i]});
  return out;
}

}  // namespace legtune::sim
