#include "legtune/core/gait_model.hpp"

#include <algorithm>
#include <cmath>

namespace legtune {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

/// Index i with grid[i] ≤ x < grid[i + 1] and the fraction, x clamped to the grid.
void locate(std::span<const double> grid, double x, int& lo, int& hi, double& t, bool& clamped) {
  const int n = static_cast<int>(grid.size());
  if (n <= 1 || x <= grid.front()) {
    clamped = clamped || (n > 0 && x < grid.front());
    lo = hi = 0;
    t = 0.0;
    return;
  }
  if (x >= grid.back()) {
    clamped = clamped || x > grid.back();
    lo = hi = n - 1;
    t = 0.0;
    return;
  }
  hi = static_cast<int>(std::upper_bound(grid.begin(), grid.end(), x) - grid.begin());
  lo = hi - 1;
  t = (x - grid[lo]) / (grid[hi] - grid[lo]);
}

/// Σ_n c_n P̃_n(x) over a bilinear mix of the nodes' coefficient blocks.
double mixed_legendre(const TaskWeights& w, int incline_count, std::span<const double> coeffs,
                      int order, double x) {
  double basis[kMaxPolynomialOrder + 1];
  shifted_legendre(x, order, basis);
  double sum = 0.0;
  for (int n = 0; n <= order; ++n) {
    sum += basis[n] * interpolate_nodes(w, incline_count, coeffs, order + 1, n);
  }
  return sum;
}

double normalized(double x, double lo, double hi) {
  return hi > lo ? std::clamp((x - lo) / (hi - lo), 0.0, 1.0) : 0.0;
}

}  // namespace

double table_at(std::span<const double> table, double x) noexcept {
  if (table.empty()) return 0.0;
  if (table.size() == 1) return table[0];
  const double pos = std::clamp(x, 0.0, 1.0) * static_cast<double>(table.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(pos), table.size() - 2);
  const double t = pos - static_cast<double>(i);
  return (1.0 - t) * table[i] + t * table[i + 1];
}

void shifted_legendre(double x, int order, double* out) noexcept {
  const double t = 2.0 * x - 1.0;
  out[0] = 1.0;
  if (order >= 1) out[1] = t;
  for (int n = 1; n < order; ++n) {
    out[n + 1] = ((2.0 * n + 1.0) * t * out[n] - n * out[n - 1]) / (n + 1.0);
  }
}

double shifted_legendre_sum(std::span<const double> coefficients, double x) noexcept {
  double basis[kMaxPolynomialOrder + 1];
  const int order = static_cast<int>(coefficients.size()) - 1;
  if (order < 0 || order > kMaxPolynomialOrder) return 0.0;
  shifted_legendre(x, order, basis);
  double sum = 0.0;
  for (int n = 0; n <= order; ++n) sum += coefficients[static_cast<std::size_t>(n)] * basis[n];
  return sum;
}

void bernstein(double x, int degree, double* out) noexcept {
  // de Casteljau-style build-up: stable for x in [0, 1].
  out[0] = 1.0;
  for (int d = 1; d <= degree; ++d) {
    out[d] = x * out[d - 1];
    for (int i = d - 1; i >= 1; --i) out[i] = (1.0 - x) * out[i] + x * out[i - 1];
    out[0] *= (1.0 - x);
  }
}

void fourier_basis(double s, double* out) noexcept {
  // One sin/cos pair, then the angle-addition recurrence (a rotation per harmonic): the real-time
  // controller evaluates this every swing tick for both joints, and 20 trigonometric calls were
  // half of a tick's cost. The recurrence's error grows like m·ε (< 1e-14 at m = 10).
  const double c1 = std::cos(kTwoPi * s), s1 = std::sin(kTwoPi * s);
  out[0] = 1.0;
  double c = c1, sn = s1;
  for (int m = 1; m <= kFourierDegree; ++m) {
    out[2 * m - 1] = c;
    out[2 * m] = sn;
    const double next_c = c * c1 - sn * s1;
    sn = sn * c1 + c * s1;
    c = next_c;
  }
}

TaskWeights task_weights(std::span<const double> speeds, std::span<const double> inclines,
                         double speed, double incline) noexcept {
  TaskWeights w;
  locate(speeds, speed, w.speed_lo, w.speed_hi, w.speed_t, w.clamped);
  locate(inclines, incline, w.incline_lo, w.incline_hi, w.incline_t, w.clamped);
  return w;
}

double interpolate_nodes(const TaskWeights& w, int incline_count, std::span<const double> values,
                         int stride, int offset) noexcept {
  auto at = [&](int iv, int ig) {
    return values[static_cast<std::size_t>((iv * incline_count + ig) * stride + offset)];
  };
  const double lo = (1.0 - w.incline_t) * at(w.speed_lo, w.incline_lo) +
                    w.incline_t * at(w.speed_lo, w.incline_hi);
  const double hi = (1.0 - w.incline_t) * at(w.speed_hi, w.incline_lo) +
                    w.incline_t * at(w.speed_hi, w.incline_hi);
  return (1.0 - w.speed_t) * lo + w.speed_t * hi;
}

double evaluate_toe_off(const StanceJointView& m, double speed, double incline) noexcept {
  if (m.toe_off_phase.empty()) return 0.6;
  const TaskWeights w = task_weights(m.speeds_mps, m.inclines_deg, speed, incline);
  return interpolate_nodes(w, static_cast<int>(m.inclines_deg.size()), m.toe_off_phase, 1, 0);
}

namespace {

ImpedanceParams stance_at(const StanceJointView& m, double s, double speed, double incline,
                          bool project) noexcept {
  ImpedanceParams out;
  if (m.speeds_mps.empty() || m.inclines_deg.empty() || m.order < 0 ||
      m.order > kMaxPolynomialOrder) {
    return out;
  }
  const TaskWeights w = task_weights(m.speeds_mps, m.inclines_deg, speed, incline);
  const int ni = static_cast<int>(m.inclines_deg.size());
  const double toe_off =
      interpolate_nodes(w, ni, m.toe_off_phase, 1, 0);
  const double x = toe_off > 0.0 ? std::clamp(s / toe_off, 0.0, 1.0) : 0.0;
  double k = mixed_legendre(w, ni, m.stiffness, m.order, x);
  const double p = mixed_legendre(w, ni, m.equilibrium_torque, m.order, x);
  double b = mixed_legendre(w, ni, m.damping, m.order, x);
  if (project && !m.stiffness_min.empty()) k = std::max(k, table_at(m.stiffness_min, x));
  if (project && !m.damping_min.empty()) b = std::max(b, table_at(m.damping_min, x));
  if (project && !m.damping_max.empty()) b = std::min(b, table_at(m.damping_max, x));
  out.stiffness = k;
  out.damping = b;
  out.equilibrium = k > 1e-9 ? p / k : 0.0;
  return out;
}

}  // namespace

ImpedanceParams evaluate_stance(const StanceJointView& m, double s, double speed,
                                double incline) noexcept {
  return stance_at(m, s, speed, incline, true);
}

ImpedanceParams evaluate_stance_unprojected(const StanceJointView& m, double s, double speed,
                                            double incline) noexcept {
  return stance_at(m, s, speed, incline, false);
}

double evaluate_swing(const SwingJointView& m, double s, double speed, double incline) noexcept {
  return evaluate_swing_reference(m, s, speed, incline).angle;
}

SwingReference evaluate_swing_reference(const SwingJointView& m, double s, double speed,
                                        double incline) noexcept {
  const int nv = m.speed_degree + 1, ng = m.incline_degree + 1;
  if (m.speed_degree < 0 || m.speed_degree > kMaxBernsteinDegree || m.incline_degree < 0 ||
      m.incline_degree > kMaxBernsteinDegree ||
      m.weights.size() != static_cast<std::size_t>(kFourierFunctions * nv * ng)) {
    return {};
  }
  double bv[kMaxBernsteinDegree + 1], bg[kMaxBernsteinDegree + 1], bs[kFourierFunctions];
  bernstein(normalized(speed, m.speed_min_mps, m.speed_max_mps), m.speed_degree, bv);
  bernstein(normalized(incline, m.incline_min_deg, m.incline_max_deg), m.incline_degree, bg);
  fourier_basis(s, bs);
  double c[kFourierFunctions];
  std::size_t i = 0;
  for (int k = 0; k < kFourierFunctions; ++k) {
    c[k] = 0.0;
    for (int a = 0; a < nv; ++a) {
      for (int b = 0; b < ng; ++b) c[k] += m.weights[i++] * bv[a] * bg[b];
    }
  }
  SwingReference out;
  out.angle = c[0];
  for (int h = 1; h <= kFourierDegree; ++h) {
    // b = cos 2πhs, sin 2πhs; db/ds = −2πh sin 2πhs, 2πh cos 2πhs.
    out.angle += c[2 * h - 1] * bs[2 * h - 1] + c[2 * h] * bs[2 * h];
    out.rate_per_cycle += kTwoPi * h * (c[2 * h] * bs[2 * h - 1] - c[2 * h - 1] * bs[2 * h]);
  }
  return out;
}

ImpedanceParams evaluate_sit_stand(const SitStandJointView& m, double s, double w) noexcept {
  ImpedanceParams out;
  const double x = std::clamp(s, 0.0, 1.0);
  const double k = std::max(shifted_legendre_sum(m.stiffness, x), m.stiffness_min);
  const double b =
      std::clamp(shifted_legendre_sum(m.damping, x), m.damping_min, m.damping_max);
  double f = 0.0;
  if (m.velocity_dependent && m.saturation_velocity_rad_s > 0.0 && std::isfinite(w)) {
    f = std::clamp(m.velocity_direction * w / m.saturation_velocity_rad_s, 0.0, 1.0);
  }
  const double p = shifted_legendre_sum(m.equilibrium_torque_1, x) +
                   f * shifted_legendre_sum(m.equilibrium_torque_2, x);
  out.stiffness = k;
  out.damping = b;
  out.equilibrium = k > 1e-9 ? p / k : 0.0;
  return out;
}

}  // namespace legtune
