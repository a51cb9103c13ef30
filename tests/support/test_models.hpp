#pragma once
#include <cmath>

#include "legtune/control/controller_model.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/core/units.hpp"

// Hand-built GaitModels for the controller tests (the fitter lives elsewhere): polynomial K, θ_eq,
// B in stance, a swing reference made of a few Fourier weights, a simple sit-stand model.

namespace legtune::test {

/// Stance over a 3 × 5 task grid: K(x) = k0 (1 + 0.5 x) + 0.2 v, θ_eq = eq0 + 0.1 x, B = b0, all
/// per kg; toe-off 0.62 − 0.05 (v − 1). Swing: θ_d = mean + amp·cos 2π(s − peak) (+ incline term).
inline GaitModel make_gait_model(double stiffness_scale = 1.0) {
  GaitModel g;
  const double speeds[] = {0.8, 1.0, 1.2};
  const double inclines[] = {-10, -5, 0, 5, 10};
  for (int j = 0; j < 2; ++j) {
    StanceJointModel& s = g.stance[static_cast<std::size_t>(j)];
    s.joint = j == 0 ? Joint::kKnee : Joint::kAnkle;
    s.order = 4;
    s.speeds_mps.assign(std::begin(speeds), std::end(speeds));
    s.inclines_deg.assign(std::begin(inclines), std::end(inclines));
    const double k0 = (j == 0 ? 3.0 : 5.0) * stiffness_scale;
    const double eq0 = j == 0 ? 0.15 : 0.05;
    for (double v : speeds) {
      for (double incline : inclines) {
        s.toe_off_phase.push_back(0.62 - 0.05 * (v - 1.0));
        // Shifted-Legendre coefficients: P̃0 = 1, P̃1 = 2x − 1, so a + b x = (a + b/2) + (b/2) P̃1.
        const double ka = k0 + 0.2 * v, kb = 0.5 * k0;
        const double k_coeffs[5] = {ka + kb / 2, kb / 2, 0, 0, 0};
        // P = K θ_eq with θ_eq = eq0 + 0.001 incline + 0.1 x: quadratic in x.
        const double e0 = eq0 + 0.001 * incline, e1 = 0.1;
        // (ka + kb x)(e0 + e1 x) = ka e0 + (ka e1 + kb e0) x + kb e1 x²;
        // x² = 1/3 + P̃1/2 + P̃2/6 on [0, 1].
        const double c0 = ka * e0, c1 = ka * e1 + kb * e0, c2 = kb * e1;
        const double p_coeffs[5] = {c0 + c1 / 2 + c2 / 3, c1 / 2 + c2 / 2, c2 / 6, 0, 0};
        const double b_coeffs[5] = {j == 0 ? 0.05 : 0.03, 0, 0, 0, 0};
        for (int n = 0; n < 5; ++n) {
          s.stiffness.push_back(k_coeffs[n]);
          s.equilibrium_torque.push_back(p_coeffs[n]);
          s.damping.push_back(b_coeffs[n]);
        }
      }
    }
    s.stiffness_min.assign(11, 0.5);
    s.damping_min.assign(11, 0.0);
    s.damping_max.assign(11, 0.5);

    SwingJointModel& w = g.swing[static_cast<std::size_t>(j)];
    w.joint = s.joint;
    w.speed_degree = 2;
    w.incline_degree = 3;
    w.weights.assign(static_cast<std::size_t>(kFourierFunctions * 3 * 4), 0.0);
    const double mean = j == 0 ? 0.5 : 0.0;
    const double amp = j == 0 ? 0.45 : 0.15;
    const double peak = 0.72;
    // θ_d = mean + amp cos 2π(s − peak) = mean + amp cos(2π peak) cos 2πs + amp sin(2π peak) sin
    // 2πs. Bernstein bases sum to one, so putting a weight on every (a, b) gives a task-free term.
    auto set_all = [&](int k, double value) {
      for (int ab = 0; ab < 12; ++ab) w.weights[static_cast<std::size_t>(k * 12 + ab)] = value;
    };
    set_all(0, mean);
    set_all(1, amp * std::cos(2 * kPi * peak));
    set_all(2, amp * std::sin(2 * kPi * peak));
    // A small incline dependence on the constant term (b = 3: steepest uphill).
    for (int a = 0; a < 3; ++a) w.weights[static_cast<std::size_t>(a * 4 + 3)] += 0.05;

    SitStandJointModel& t = g.sit_stand[static_cast<std::size_t>(j)];
    t.joint = s.joint;
    t.order = 4;
    t.stiffness = {4.0 * stiffness_scale, -1.0, 0, 0, 0};
    t.damping = {0.1, 0, 0, 0, 0};
    // e₁ = 0.8 rad (seated side) falling to 0.05 at standing: P₁ = K e₁.
    t.equilibrium_torque_1 = {4.0 * stiffness_scale * 0.4, -1.2, 0, 0, 0};
    t.equilibrium_torque_2 = {0.4, 0, 0, 0, 0};
    t.velocity_dependent = j == 0;
  }
  g.sit_stand_phase = {1.4, 0.0};
  return g;
}

inline control::ControllerModel make_controller_model(double stiffness_scale = 1.0,
                                                      double mass = 75.0) {
  return control::compile_controller_model(make_gait_model(stiffness_scale), mass);
}

}  // namespace legtune::test
