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

ReplayReport replay_dataset(control::Controller& controller, const Dataset& data,
                            std::optional<std::size_t> subject, const ReplaySettings& settings) {
  ReplayReport report;
  report.rate_hz = settings.rate_hz;
  report.warmup_strides = settings.warmup_strides;
  const double package_mass = controller.active_model().user_mass_kg;
  double phase_sq = 0.0;
  TimingAccumulator hs, to;
  std::map<std::pair<Task, int>, TorqueAccumulator> torque;
  for (const Trial& trial : data.trials()) {
    if (trial.task.activity != Activity::kWalk) continue;
    if (subject && trial.subject != *subject) continue;
    if (trial.stride_count() <= settings.warmup_strides + 1) continue;
    const ReplayTrace trace =
        run_trial(controller, trial, data.subjects()[trial.subject].mass_kg, settings);
    ++report.trials;
    report.strides += trial.stride_count() - settings.warmup_strides;
    std::vector<double> to_stance, to_swing;
    switch_times(trace, to_stance, to_swing);
    double start = 0.0, trial_sq = 0.0;
    std::size_t trial_n = 0;
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(trial.stride_count()); ++j) {
      const double duration = trial.stride_duration_s[j];
      if (static_cast<std::size_t>(j) >= settings.warmup_strides) {
        hs.add(start, to_stance, duration / 4);
        to.add(start + trial.toe_off_phase[j] * duration, to_swing, duration / 4);
      }
      start += duration;
    }
    bool faulted = false;
    for (std::size_t k = 0; k < trace.ticks.size(); ++k) {
      const ReplayTick& t = trace.ticks[k];
      const ControllerOutputs& o = trace.outputs[k];
      const bool fault = (o.status_flags & control::kFaultMask) != 0;
      if (fault && !faulted) ++report.safety_events;
      if (fault) ++report.fault_ticks;
      faulted = fault;
      if (t.stride < settings.warmup_strides) continue;
      ++report.ticks;
      const double e = wrapped(o.phase - t.true_phase);
      trial_sq += e * e;
      ++trial_n;
      const double ref[2] = {t.knee_moment_Nm_per_kg, t.ankle_moment_Nm_per_kg};
      for (int j = 0; j < 2; ++j) {
        TorqueAccumulator& acc = torque[{trial.task, j}];
        const double commanded = o.joints[static_cast<std::size_t>(j)].torque_Nm / package_mass;
        acc.sq_error += (commanded - ref[j]) * (commanded - ref[j]);
        acc.sq_reference += ref[j] * ref[j];
        ++acc.n;
      }
    }
    phase_sq += trial_sq;
    if (trial_n) {
      report.worst_trial_phase_rmse_pct =
          std::max(report.worst_trial_phase_rmse_pct,
                   100.0 * std::sqrt(trial_sq / static_cast<double>(trial_n)));
    }
  }
  if (report.trials == 0) {
    throw_unexpected("replay", "trials",
                     "at least one walking trial with more strides than the warm-up", "none");
  }
  report.phase_rmse_pct =
      100.0 * std::sqrt(phase_sq / static_cast<double>(std::max<std::size_t>(report.ticks, 1)));
  report.heel_strike = hs.result();
  report.toe_off = to.result();
  for (const auto& [key, acc] : torque) {
    const double n = static_cast<double>(std::max<std::size_t>(acc.n, 1));
    report.torque.push_back({key.first, key.second == 0 ? Joint::kKnee : Joint::kAnkle,
                             std::sqrt(acc.sq_error / n), std::sqrt(acc.sq_reference / n), acc.n});
  }
  return report;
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
