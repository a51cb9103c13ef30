#include "legtune/tuning/adjustments.hpp"

#include <algorithm>
#include <cmath>

#include "legtune/core/units.hpp"

namespace legtune::tuning {

using data::Curve;

namespace {

constexpr int kN = static_cast<int>(kPhasePoints);

Curve bump_curve(double centre, double half_width, double height) {
  Curve out;
  for (int k = 0; k < kN; ++k) {
    out[k] = height * compact_bump((phase_at(static_cast<std::size_t>(k)) - centre) / half_width);
  }
  return out;
}

int first_index_at_or_after(double phase) {
  return std::clamp(static_cast<int>(std::ceil(phase * kN - 1e-9)), 0, kN - 1);
}

}  // namespace

double compact_bump(double x) {
  if (std::abs(x) >= 1.0) return 0.0;
  const double q = 1.0 - x * x;
  return q * q * q * q;
}

SwingBumpPlacement place_swing_bump(const Curve& knee, double toe_off) {
  const int start = first_index_at_or_after(toe_off);
  Eigen::Index at = 0;
  knee.segment(start, kN - start).maxCoeff(&at);
  SwingBumpPlacement p;
  p.peak_phase = phase_at(static_cast<std::size_t>(start + at));
  p.half_width = std::max(std::min(p.peak_phase - toe_off, 1.0 - p.peak_phase), 1.0 / kN);
  return p;
}

Curve swing_flexion_offset(const Curve& knee, double toe_off, double flexion_deg) {
  if (flexion_deg == 0.0) return Curve::Zero();
  const auto p = place_swing_bump(knee, toe_off);
  return bump_curve(p.peak_phase, p.half_width, deg_to_rad(flexion_deg));
}

namespace {

/// The most negative torque of `torque` scaled by 1 + height·bump over the bump `p`.
double scaled_peak(const Curve& torque, const PushOffBumpPlacement& p, double height) {
  return (torque.array() * (Curve::Ones() + bump_curve(p.peak_phase, p.half_width, height)).array())
      .minCoeff();
}

}  // namespace

PushOffBumpPlacement place_push_off_bump(const Curve& torque, double toe_off, double push_off_pct) {
  const int end = first_index_at_or_after(toe_off);
  Eigen::Index at = 0;
  const double peak = torque.head(std::max(end, 1)).minCoeff(&at);
  PushOffBumpPlacement p;
  p.peak_phase = phase_at(static_cast<std::size_t>(at));
  // Late stance starts at ~30 % of the cycle (Perry's gait phases: terminal stance from 31 %);
  // the bump reaches back there and, symmetric, past toe-off where the torque is ~0 anyway.
  p.half_width = std::max(p.peak_phase - 0.30, 0.05);
  // A reduction lowers the peak below its shoulders: the reduced torque's peak would move to the
  // start of late stance and change by much less than asked (−90 % gave −33 % on the synthetic
  // level torque). The bump is widened, at most back to heel strike, until the reduced torque's
  // peak is the scaled peak itself (bisection: the scaled peak only rises with the width).
  const double height = push_off_pct / 100.0;
  if (height >= 0.0 || peak >= 0.0) return p;
  const double target = (1.0 + height) * peak;
  const auto reaches = [&](double width) {
    return scaled_peak(torque, {p.peak_phase, width}, height) >= target - 1e-12 * std::abs(peak);
  };
  double narrow = p.half_width, wide = std::max(p.peak_phase, p.half_width);
  if (reaches(narrow)) return p;
  if (!reaches(wide)) return {p.peak_phase, wide};
  for (int i = 0; i < 60 && wide - narrow > 1e-12; ++i) {
    const double mid = 0.5 * (narrow + wide);
    (reaches(mid) ? wide : narrow) = mid;
  }
  return {p.peak_phase, wide};
}

Curve push_off_scale(const Curve& torque, double toe_off, double push_off_pct) {
  const auto p = place_push_off_bump(torque, toe_off, push_off_pct);
  return Curve::Ones() + bump_curve(p.peak_phase, p.half_width, push_off_pct / 100.0);
}

Curve push_off_offset(const Curve& torque, double toe_off, double push_off_pct) {
  if (push_off_pct == 0.0) return Curve::Zero();
  return (torque.array() * push_off_scale(torque, toe_off, push_off_pct).array() - torque.array())
      .matrix();
}

}  // namespace legtune::tuning
