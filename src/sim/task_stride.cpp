#include "legtune/sim/task_stride.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/core/units.hpp"
#include "legtune/fit/training_set.hpp"

namespace legtune::sim {

using data::Channel;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// A thigh file is a few strides at up to a few kHz.
constexpr FileKind kThighFileKind{"thigh trajectory file", std::size_t{64} << 20};

}  // namespace

namespace {

double jerk_of(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double s) {
  double j = 0.0;
  for (Eigen::Index k = 1; k <= a.size(); ++k) {
    const double w = kTwoPi * static_cast<double>(k), x = w * s;
    j += w * w * w * (a[k - 1] * std::sin(x) - b[k - 1] * std::cos(x));
  }
  return j;
}

/// Cubic Hermite on [0, h] from end values and slopes, at u ∈ [0, 1].
double hermite(double y0, double d0, double y1, double d1, double h, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * h * d0 + (-2 * u3 + 3 * u2) * y1 +
         (u3 - u2) * h * d1;
}

}  // namespace

PeriodicCurve::PeriodicCurve(const Eigen::Ref<const Eigen::VectorXd>& samples) {
  const auto n = samples.size();
  if (n < 8) throw_out_of_bounds("PeriodicCurve", "samples", static_cast<double>(n), 8, 1e9);
  const int h = std::min<int>(kHarmonics, static_cast<int>(n / 2) - 1);
  mean_ = samples.mean();
  a_ = Eigen::VectorXd::Zero(h);
  b_ = Eigen::VectorXd::Zero(h);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double angle = kTwoPi * static_cast<double>(i) / static_cast<double>(n);
    for (int k = 1; k <= h; ++k) {
      a_[k - 1] += 2.0 / static_cast<double>(n) * samples[i] * std::cos(k * angle);
      b_[k - 1] += 2.0 / static_cast<double>(n) * samples[i] * std::sin(k * angle);
    }
  }
  table_.resize(kTablePoints);
  jerk_.resize(kTablePoints);
  for (int i = 0; i < kTablePoints; ++i) {
    const double s = static_cast<double>(i) / kTablePoints;
    table_[i] = series(s);
    jerk_[i] = jerk_of(a_, b_, s);
  }
}

PeriodicCurve::Point PeriodicCurve::series(double s) const {
  Point p{mean_, 0.0, 0.0};
  // cos kx, sin kx by the angle-addition recurrence: one sin/cos pair per evaluation.
  const double c1 = std::cos(kTwoPi * s), s1 = std::sin(kTwoPi * s);
  double c = 1.0, sn = 0.0;
  for (Eigen::Index k = 1; k <= a_.size(); ++k) {
    const double c_next = c * c1 - sn * s1;
    sn = sn * c1 + c * s1;
    c = c_next;
    const double w = kTwoPi * static_cast<double>(k);
    const double a = a_[k - 1], b = b_[k - 1];
    p.value += a * c + b * sn;
    p.rate += w * (b * c - a * sn);
    p.acceleration -= w * w * (a * c + b * sn);
  }
  return p;
}

PeriodicCurve::Point PeriodicCurve::at(double s) const {
  const double x = (s - std::floor(s)) * kTablePoints;
  const int i = std::min(static_cast<int>(x), kTablePoints - 1);
  const int i1 = (i + 1) % kTablePoints;
  const double u = x - i, h = 1.0 / kTablePoints;
  const Point& p0 = table_[i];
  const Point& p1 = table_[i1];
  return {hermite(p0.value, p0.rate, p1.value, p1.rate, h, u),
          hermite(p0.rate, p0.acceleration, p1.rate, p1.acceleration, h, u),
          hermite(p0.acceleration, jerk_[i], p1.acceleration, jerk_[i1], h, u)};
}

TaskStride mean_task_stride(const data::Dataset& data, const Task& task) {
  const fit::TaskKinematics k = fit::mean_kinematics(data, task, fit::TrainingSelection{});
  TaskStride s;
  s.task = task;
  s.period_s = k.stride_period_s;
  s.knee = PeriodicCurve(k.angle[prosthesis_index(Joint::kKnee)]);
  s.ankle = PeriodicCurve(k.angle[prosthesis_index(Joint::kAnkle)]);
  s.thigh = PeriodicCurve(k.thigh);
  const data::Curve grf = data::population_mean(data, task, Channel::kVerticalGrf);
  s.vertical_grf = PeriodicCurve(grf);
  s.knee_moment = PeriodicCurve(data::population_mean(data, task, Channel::kKneeMoment));
  s.ankle_moment = PeriodicCurve(data::population_mean(data, task, Channel::kAnkleMoment));
  const std::optional<double> toe_off = data::detect_toe_off(grf);
  if (!toe_off) {
    throw_unexpected("virtual leg", "toe-off of " + describe(task),
                     "the mean vertical ground reaction falling below 5 % body weight", "never");
  }
  s.toe_off_phase = *toe_off;
  return s;
}

namespace {

struct ThighSamples {
  std::vector<double> time, thigh, hip;
  std::vector<bool> heel_strike;
};

double parse_number(std::string_view field, const std::string& where) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (field.empty() || ec != std::errc{} || end != field.data() + field.size() || !std::isfinite(v))
    throw_unexpected(where, "value", "a finite number", quoted_text(field));
  return v;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

ThighSamples read_thigh_samples(const std::filesystem::path& path) {
  const std::string text = read_file(path, kThighFileKind);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string_view> header = split(line);
  const auto column = [&](std::string_view name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int t_col = column("time_s"), thigh_col = column("thigh_angle_deg");
  const int hip_col = column("hip_height_m"), hs_col = column("heel_strike");
  if (t_col < 0 || thigh_col < 0) {
    throw_unexpected(path.string(), "header", "time_s,thigh_angle_deg[,hip_height_m][,heel_strike]",
                     quoted_text(line));
  }
  ThighSamples s;
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string_view> f = split(line);
    const std::string where = path.string() + ":" + std::to_string(number);
    if (f.size() != header.size()) {
      throw_unexpected(where, "columns", std::to_string(header.size()), std::to_string(f.size()));
    }
    const double t = parse_number(f[t_col], where + " time_s");
    if (!s.time.empty() && !(t > s.time.back())) {
      throw_unexpected(where, "time_s", "increasing", std::to_string(t));
    }
    s.time.push_back(t);
    s.thigh.push_back(deg_to_rad(parse_number(f[thigh_col], where + " thigh_angle_deg")));
    if (hip_col >= 0) s.hip.push_back(parse_number(f[hip_col], where + " hip_height_m"));
    if (hs_col >= 0) s.heel_strike.push_back(parse_number(f[hs_col], where + " heel_strike") == 1);
  }
  if (s.time.size() < 8) {
    throw_out_of_bounds(path.string(), "rows", static_cast<double>(s.time.size()), 8, 1e9);
  }
  return s;
}

/// `values` between times [t0, t1) linearly resampled at 150 phase points.
Eigen::VectorXd resample_stride(const std::vector<double>& time, const std::vector<double>& values,
                                double t0, double t1) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(kPhasePoints));
  std::size_t j = 0;
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    const double t = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(out.size());
    while (j + 2 < time.size() && time[j + 1] <= t) ++j;
    const double f = std::clamp((t - time[j]) / (time[j + 1] - time[j]), 0.0, 1.0);
    out[i] = (1.0 - f) * values[j] + f * values[j + 1];
  }
  return out;
}

}  // namespace

void apply_thigh_file(TaskStride& stride, const std::filesystem::path& path) {
  const ThighSamples s = read_thigh_samples(path);
  std::vector<double> strikes;
  for (std::size_t i = 0; i < s.heel_strike.size(); ++i) {
    if (s.heel_strike[i]) strikes.push_back(s.time[i]);
  }
  if (s.heel_strike.empty()) strikes = {s.time.front(), s.time.back()};
  if (strikes.size() < 2) {
    throw_unexpected(path.string(), "heel_strike", "at least two heel strikes (one whole stride)",
                     std::to_string(strikes.size()));
  }
  const auto n = static_cast<Eigen::Index>(kPhasePoints);
  Eigen::VectorXd thigh = Eigen::VectorXd::Zero(n), hip = Eigen::VectorXd::Zero(n);
  const double strides = static_cast<double>(strikes.size() - 1);
  for (std::size_t k = 0; k + 1 < strikes.size(); ++k) {
    thigh += resample_stride(s.time, s.thigh, strikes[k], strikes[k + 1]) / strides;
    if (!s.hip.empty()) hip += resample_stride(s.time, s.hip, strikes[k], strikes[k + 1]) / strides;
  }
  const double period = (strikes.back() - strikes.front()) / strides;
  if (!(period >= 0.3 && period <= 5.0))
    throw_out_of_bounds(path.string(), "stride_s", period, 0.3, 5.0);
  stride.period_s = period;
  stride.thigh = PeriodicCurve(thigh);
  if (!s.hip.empty()) stride.hip_height = PeriodicCurve(hip);
  stride.thigh_source = path.string();
}

}  // namespace legtune::sim
