#include "legtune/assess/controller_replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"

namespace legtune::assess {

using data::Channel;
using data::Dataset;
using data::joint_velocity;
using data::StrideBlock;
using data::Trial;

namespace {

using control::ControllerOutputs;
using control::JointMode;

/// Linear interpolation at fractional index p ∈ [0, 150) of stride j, continuing into the next
/// stride's first sample (or wrapping onto the stride's own start for the last one).
double sample(const StrideBlock& block, Eigen::Index j, double p) {
  const auto n = static_cast<Eigen::Index>(kPhasePoints);
  const auto i = std::min(static_cast<Eigen::Index>(p), n - 1);
  const double f = p - static_cast<double>(i);
  const double next = i + 1 < n              ? block(i + 1, j)
                      : j + 1 < block.cols() ? block(0, j + 1)
                                             : block(0, j);
  return (1.0 - f) * block(i, j) + f * next;
}

double wrapped(double e) {
  return e - std::round(e);
}

/// Times of the controller's gait switches: to stance (heel strike) and to swing (toe-off).
void switch_times(const ReplayTrace& trace, std::vector<double>& to_stance,
                  std::vector<double>& to_swing) {
  JointMode last = JointMode::kSafe;
  for (std::size_t k = 0; k < trace.outputs.size(); ++k) {
    const JointMode m = trace.outputs[k].joints[0].mode;
    if (m == JointMode::kStance && last == JointMode::kSwing)
      to_stance.push_back(trace.ticks[k].time_s);
    if (m == JointMode::kSwing && last == JointMode::kStance)
      to_swing.push_back(trace.ticks[k].time_s);
    if (m == JointMode::kStance || m == JointMode::kSwing) last = m;
  }
}

struct TimingAccumulator {
  double sum_ms = 0.0;
  TimingError e;
  void add(double true_time, const std::vector<double>& switches, double window_s) {
    double best = 1e9;
    for (double t : switches)
      best = std::abs(t - true_time) < std::abs(best) ? t - true_time : best;
    if (std::abs(best) > window_s) {
      ++e.missed;
      return;
    }
    ++e.events;
    sum_ms += std::abs(best) * 1e3;
    e.max_abs_ms = std::max(e.max_abs_ms, std::abs(best) * 1e3);
  }
  TimingError result() const {
    TimingError r = e;
    r.mean_abs_ms = e.events ? sum_ms / static_cast<double>(e.events) : 0.0;
    return r;
  }
};

struct TorqueAccumulator {
  double sq_error = 0.0, sq_reference = 0.0;
  std::size_t n = 0;
};

}  // namespace

std::vector<ReplayTick> resample_trial(const Trial& trial, double mass_kg,
                                       const ReplaySettings& settings) {
  if (trial.task.activity != Activity::kWalk) {
    throw_unexpected("resample_trial", "task", "a walking task", describe(trial.task));
  }
  if (!(settings.rate_hz >= 50.0 && settings.rate_hz <= 10000.0)) {
    throw_out_of_bounds("resample_trial", "rate_hz", settings.rate_hz, 50.0, 10000.0);
  }
  if (!(mass_kg > 0.0)) throw_out_of_bounds("resample_trial", "mass_kg", mass_kg, 1e-9, 1e9);
  const StrideBlock& thigh = trial.channel(Channel::kThighAngle);
  const StrideBlock& knee = trial.channel(Channel::kKneeAngle);
  const StrideBlock& ankle = trial.channel(Channel::kAnkleAngle);
  const StrideBlock& grf = trial.channel(Channel::kVerticalGrf);
  const StrideBlock& knee_m = trial.channel(Channel::kKneeMoment);
  const StrideBlock& ankle_m = trial.channel(Channel::kAnkleMoment);
  const StrideBlock thigh_v = joint_velocity(trial, Channel::kThighAngle);
  const StrideBlock knee_v = joint_velocity(trial, Channel::kKneeAngle);
  const StrideBlock ankle_v = joint_velocity(trial, Channel::kAnkleAngle);
  const double dt = 1.0 / settings.rate_hz;
  const double speed =
      settings.speed_mps_override >= 0.0 ? settings.speed_mps_override : trial.task.speed_mps;

  std::vector<ReplayTick> ticks;
  double stride_start = 0.0;
  std::size_t k = 0;
  for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(trial.stride_count()); ++j) {
    const double duration = trial.stride_duration_s[j];
    for (;; ++k) {
      const double t = static_cast<double>(k) * dt;
      const double s = (t - stride_start) / duration;
      if (s >= 1.0) break;
      const double p = s * static_cast<double>(kPhasePoints);
      ReplayTick tick{};
      tick.knee_angle_deg = rad_to_deg(sample(knee, j, p));
      tick.ankle_angle_deg = rad_to_deg(sample(ankle, j, p));
      tick.knee_velocity_deg_s = rad_to_deg(sample(knee_v, j, p));
      tick.ankle_velocity_deg_s = rad_to_deg(sample(ankle_v, j, p));
      tick.thigh_angle_deg = rad_to_deg(sample(thigh, j, p));
      tick.thigh_velocity_deg_s = rad_to_deg(sample(thigh_v, j, p));
      tick.load_N = sample(grf, j, p) * mass_kg * settings.gravity_mps2;
      tick.speed_mps = speed;
      tick.incline_deg = trial.task.incline_deg;
      tick.dt_s = dt;
      tick.time_s = t;
      tick.true_phase = s;
      tick.true_stance = s < trial.toe_off_phase[j];
      tick.stride = static_cast<std::size_t>(j);
      tick.knee_moment_Nm_per_kg = sample(knee_m, j, p);
      tick.ankle_moment_Nm_per_kg = sample(ankle_m, j, p);
      ticks.push_back(tick);
    }
    stride_start += duration;
  }
  return ticks;
}

control::ControllerInputs controller_inputs(const ReplayTick& t) {
  return control::inputs_from_degrees(t, control::ModeRequest::kWalk);
}

ReplayTrace run_trial(control::Controller& controller, const Trial& trial, double mass_kg,
                      const ReplaySettings& settings) {
  ReplayTrace trace;
  trace.ticks = resample_trial(trial, mass_kg, settings);
  trace.outputs.resize(trace.ticks.size());
  controller.reset();
  for (std::size_t k = 0; k < trace.ticks.size(); ++k) {
    controller.step(controller_inputs(trace.ticks[k]), trace.outputs[k]);
  }
  return trace;
}

namespace {

/// What the replay sums over the trials it runs, turned into the report at the end.
class ReplayTotals {
 public:
  ReplayTotals(const ReplaySettings& settings, double package_mass_kg)
      : settings_(settings), package_mass_kg_(package_mass_kg) {
    report_.rate_hz = settings.rate_hz;
    report_.warmup_strides = settings.warmup_strides;
  }

  void add(const Trial& trial, const ReplayTrace& trace) {
    ++report_.trials;
    report_.strides += trial.stride_count() - settings_.warmup_strides;
    add_event_timing(trial, trace);
    add_ticks(trial, trace);
  }

  ReplayReport finish() {
    if (report_.trials == 0) {
      throw_unexpected("replay", "trials",
                       "at least one walking trial with more strides than the warm-up", "none");
    }
    report_.phase_rmse_pct =
        100.0 * std::sqrt(phase_sq_ / static_cast<double>(std::max<std::size_t>(report_.ticks, 1)));
    report_.heel_strike = heel_strike_.result();
    report_.toe_off = toe_off_.result();
    for (const auto& [key, acc] : torque_) {
      const double n = static_cast<double>(std::max<std::size_t>(acc.n, 1));
      report_.torque.push_back({key.first, key.second == 0 ? Joint::kKnee : Joint::kAnkle,
                                std::sqrt(acc.sq_error / n), std::sqrt(acc.sq_reference / n),
                                acc.n});
    }
    return report_;
  }

 private:
  /// Heel-strike and toe-off detection against the recorded events of the strides after warm-up.
  void add_event_timing(const Trial& trial, const ReplayTrace& trace) {
    std::vector<double> to_stance, to_swing;
    switch_times(trace, to_stance, to_swing);
    double start = 0.0;
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(trial.stride_count()); ++j) {
      const double duration = trial.stride_duration_s[j];
      if (static_cast<std::size_t>(j) >= settings_.warmup_strides) {
        heel_strike_.add(start, to_stance, duration / 4);
        toe_off_.add(start + trial.toe_off_phase[j] * duration, to_swing, duration / 4);
      }
      start += duration;
    }
  }

  /// Safety events over every tick; phase and torque errors over the ticks after warm-up.
  void add_ticks(const Trial& trial, const ReplayTrace& trace) {
    double trial_sq = 0.0;
    std::size_t trial_n = 0;
    bool faulted = false;
    for (std::size_t k = 0; k < trace.ticks.size(); ++k) {
      const ReplayTick& t = trace.ticks[k];
      const ControllerOutputs& o = trace.outputs[k];
      const bool fault = (o.status_flags & control::kFaultMask) != 0;
      if (fault && !faulted) ++report_.safety_events;
      if (fault) ++report_.fault_ticks;
      faulted = fault;
      if (t.stride < settings_.warmup_strides) continue;
      ++report_.ticks;
      const double e = wrapped(o.phase - t.true_phase);
      trial_sq += e * e;
      ++trial_n;
      add_torque_errors(trial.task, t, o);
    }
    phase_sq_ += trial_sq;
    if (trial_n) {
      report_.worst_trial_phase_rmse_pct =
          std::max(report_.worst_trial_phase_rmse_pct,
                   100.0 * std::sqrt(trial_sq / static_cast<double>(trial_n)));
    }
  }

  /// Commanded against recorded moment, per kg of the package's user, for knee and ankle.
  void add_torque_errors(const Task& task, const ReplayTick& t, const ControllerOutputs& o) {
    const double ref[2] = {t.knee_moment_Nm_per_kg, t.ankle_moment_Nm_per_kg};
    for (int j = 0; j < 2; ++j) {
      TorqueAccumulator& acc = torque_[{task, j}];
      const double commanded = o.joints[static_cast<std::size_t>(j)].torque_Nm / package_mass_kg_;
      acc.sq_error += (commanded - ref[j]) * (commanded - ref[j]);
      acc.sq_reference += ref[j] * ref[j];
      ++acc.n;
    }
  }

  const ReplaySettings& settings_;
  double package_mass_kg_;
  ReplayReport report_;
  double phase_sq_ = 0.0;
  TimingAccumulator heel_strike_, toe_off_;
  std::map<std::pair<Task, int>, TorqueAccumulator> torque_;
};

}  // namespace

ReplayReport replay_dataset(control::Controller& controller, const Dataset& data,
                            std::optional<std::size_t> subject, const ReplaySettings& settings) {
  ReplayTotals totals(settings, controller.active_model().user_mass_kg);
  for (const Trial& trial : data.trials()) {
    if (trial.task.activity != Activity::kWalk) continue;
    if (subject && trial.subject != *subject) continue;
    if (trial.stride_count() <= settings.warmup_strides + 1) continue;
    totals.add(trial,
               run_trial(controller, trial, data.subjects()[trial.subject].mass_kg, settings));
  }
  return totals.finish();
}

nlohmann::json to_json(const ReplayReport& r) {
  nlohmann::json torque = nlohmann::json::array();
  for (const TaskJointTorqueError& e : r.torque) {
    torque.push_back({{"speed_mps", e.task.speed_mps},
                      {"incline_deg", e.task.incline_deg},
                      {"joint", std::string(to_string(e.joint))},
                      {"torque_rmse_Nm_per_kg", e.rmse_Nm_per_kg},
                      {"reference_rms_Nm_per_kg", e.reference_rms_Nm_per_kg},
                      {"ticks", e.ticks}});
  }
  auto timing = [](const TimingError& t) {
    return nlohmann::json{{"mean_abs_error_ms", t.mean_abs_ms},
                          {"max_abs_error_ms", t.max_abs_ms},
                          {"events", t.events},
                          {"missed", t.missed}};
  };
  return {{"rate_hz", r.rate_hz},
          {"warmup_strides", r.warmup_strides},
          {"trials", r.trials},
          {"scored_strides", r.strides},
          {"scored_ticks", r.ticks},
          {"phase_rmse_pct", r.phase_rmse_pct},
          {"worst_trial_phase_rmse_pct", r.worst_trial_phase_rmse_pct},
          {"heel_strike_timing", timing(r.heel_strike)},
          {"toe_off_timing", timing(r.toe_off)},
          {"torque_vs_reference", torque},
          {"safety_events", r.safety_events},
          {"fault_ticks", r.fault_ticks}};
}

std::string trace_csv(const ReplayTrace& trace) {
  std::string out =
      "knee_angle_deg,ankle_angle_deg,knee_velocity_deg_s,ankle_velocity_deg_s,thigh_angle_deg,"
      "thigh_velocity_deg_s,load_N,speed_mps,incline_deg,dt_s,mode_request,"
      "knee_stiffness_Nm_per_rad,knee_damping_Nms_per_rad,knee_equilibrium_deg,knee_torque_Nm,"
      "ankle_stiffness_Nm_per_rad,ankle_damping_Nms_per_rad,ankle_equilibrium_deg,ankle_torque_Nm,"
      "phase,knee_mode,ankle_mode,status_flags\n";
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g,", v);
    out += buf;
  };
  for (std::size_t k = 0; k < trace.ticks.size(); ++k) {
    const ReplayTick& t = trace.ticks[k];
    const ControllerOutputs& o = trace.outputs[k];
    for (double v : {t.knee_angle_deg, t.ankle_angle_deg, t.knee_velocity_deg_s,
                     t.ankle_velocity_deg_s, t.thigh_angle_deg, t.thigh_velocity_deg_s, t.load_N,
                     t.speed_mps, t.incline_deg, t.dt_s}) {
      num(v);
    }
    out += "0,";
    for (const control::JointCommand& c : o.joints) {
      num(c.stiffness_Nm_per_rad);
      num(c.damping_Nms_per_rad);
      num(rad_to_deg(c.equilibrium_rad));
      num(c.torque_Nm);
    }
    num(o.phase);
    std::snprintf(buf, sizeof buf, "%d,%d,%u\n", static_cast<int>(o.joints[0].mode),
                  static_cast<int>(o.joints[1].mode), o.status_flags);
    out += buf;
  }
  return out;
}

}  // namespace legtune::assess
