#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "qp_problems.hpp"

// KKT conditions checked without the solver's own residual code (kkt_residuals / the residuals a
// result reports share one implementation, so they cannot vouch for each other): here the Hessian
// is formed densely from its factor, every condition is computed in plain loops, and the
// residual function itself is held to numbers worked out by hand on a tiny problem.

namespace legtune::qp {
namespace {

using test::Rng;

/// H = RᵀR (or the given dense H, symmetrized from its lower triangle as documented).
Eigen::MatrixXd dense_hessian(const QpProblem& p) {
  if (p.hessian_factor.size() > 0) {
    const Eigen::MatrixXd r = p.hessian_factor.triangularView<Eigen::Upper>();
    return r.transpose() * r;
  }
  Eigen::MatrixXd h = p.hessian.triangularView<Eigen::Lower>();
  h.triangularView<Eigen::StrictlyUpper>() = p.hessian.triangularView<Eigen::StrictlyLower>().transpose();
  return h;
}

struct Violations {
  double stationarity = 0.0, equality = 0.0, inequality = 0.0, negative_multiplier = 0.0,
         complementarity = 0.0;
};

/// Absolute violations, loop by loop.
Violations independent_kkt(const QpProblem& p, const QpResult& r) {
  const Eigen::MatrixXd h = dense_hessian(p);
  const auto n = p.linear.size();
  Violations v;
  for (Eigen::Index i = 0; i < n; ++i) {
    double g = p.linear[i];
    for (Eigen::Index k = 0; k < n; ++k) g += h(i, k) * r.x[k];
    for (Eigen::Index e = 0; e < p.equality_rhs.size(); ++e)
      g -= p.equality_matrix(e, i) * r.equality_multipliers[e];
    for (Eigen::Index c = 0; c < p.inequality_rhs.size(); ++c)
      g -= p.inequality_matrix(c, i) * r.inequality_multipliers[c];
    v.stationarity = std::max(v.stationarity, std::abs(g));
  }
  for (Eigen::Index e = 0; e < p.equality_rhs.size(); ++e) {
    double ax = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) ax += p.equality_matrix(e, k) * r.x[k];
    v.equality = std::max(v.equality, std::abs(ax - p.equality_rhs[e]));
  }
  for (Eigen::Index c = 0; c < p.inequality_rhs.size(); ++c) {
    double ax = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) ax += p.inequality_matrix(c, k) * r.x[k];
    const double slack = ax - p.inequality_rhs[c], lambda = r.inequality_multipliers[c];
    v.inequality = std::max(v.inequality, -slack);
    v.negative_multiplier = std::max(v.negative_multiplier, -lambda);
    v.complementarity = std::max(v.complementarity, std::abs(lambda * slack));
  }
  return v;
}

double objective(const QpProblem& p, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(dense_hessian(p) * x) + p.linear.dot(x);
}

/// KKT by hand plus a direct optimality probe: no feasible point along random directions (moved
/// back into the feasible set by a line search on the inequalities) has a lower objective.
void expect_optimal(const QpProblem& p, const QpResult& r, Rng& rng, double scale) {
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  const Violations v = independent_kkt(p, r);
  const double tol = 1e-8 * scale;
  EXPECT_LE(v.stationarity, tol);
  EXPECT_LE(v.equality, tol);
  EXPECT_LE(v.inequality, tol);
  EXPECT_LE(v.negative_multiplier, tol);
  EXPECT_LE(v.complementarity, tol);
  // Only listed constraints carry a multiplier.
  for (Eigen::Index c = 0; c < r.inequality_multipliers.size(); ++c) {
    if (std::find(r.active_set.begin(), r.active_set.end(), c) == r.active_set.end()) {
      EXPECT_EQ(r.inequality_multipliers[c], 0.0) << c;
    }
  }
  if (p.equality_rhs.size() == 0) {
    const double f0 = objective(p, r.x);
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd d = rng.normal_vector(static_cast<int>(r.x.size()));
      // Largest step along d that keeps every inequality satisfied.
      double step = 1e-3;
      for (Eigen::Index c = 0; c < p.inequality_rhs.size(); ++c) {
        const double rate = p.inequality_matrix.row(c).dot(d);
        const double slack = p.inequality_matrix.row(c).dot(r.x) - p.inequality_rhs[c];
        if (rate < 0) step = std::min(step, std::max(slack, 0.0) / -rate);
      }
      if (step <= 0.0) continue;
      EXPECT_GE(objective(p, r.x + step * d), f0 - 1e-12 * (1 + std::abs(f0)));
    }
  }
}

TEST(QpKktIndependent, RandomProblemsSatisfyKktComputedLoopByLoop) {
  Rng rng(21);
  QpSolver solver;
  QpResult r;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 5 + trial % 11, m_in = 10 * n;
    const QpProblem p = test::make_random_feasible_problem(rng, n, m_in, 100.0, trial % 3 == 0);
    solver.solve(p, r);
    const double scale = 1.0 + p.linear.lpNorm<Eigen::Infinity>() +
                         p.inequality_rhs.lpNorm<Eigen::Infinity>() +
                         (r.inequality_multipliers.size() ? r.inequality_multipliers.lpNorm<Eigen::Infinity>() : 0.0);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_optimal(p, r, rng, scale);
  }
}

TEST(QpKktIndependent, StanceLikeProblemsSatisfyKktComputedLoopByLoop) {
  Rng rng(22);
  QpSolver solver;
  for (int trial = 0; trial < 20; ++trial) {
    const QpProblem p = test::make_stance_like_problem(rng, rng.uniform(0.5, 2.0));
    const QpResult r = solver.solve(p);
    ASSERT_GE(r.active_set.size(), 1u);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_optimal(p, r, rng, 1.0 + p.linear.lpNorm<Eigen::Infinity>());
  }
}

// The residual function against numbers worked out by hand, on a candidate that is wrong in
// every condition (so each residual is non-zero and its formula is exercised):
//   min ½(2x₀² + 4x₁²) − 2x₀ − 4x₁  s.t.  x₀ + x₁ = 1,  x₀ ≥ 0.2,  x₁ ≥ 0.3
//   candidate x = (0.1, 0.5), ν = 0.5, λ = (−0.25, 0.75)
//   Hx = (0.2, 2), g = (−2, −4), A_eqᵀν = (0.5, 0.5), A_inᵀλ = (−0.25, 0.75)
//   stationarity: Hx + g − A_eqᵀν − A_inᵀλ = (−2.05, −3.25): 3.25 / (1 + max(2, 4, 0.5, 0.75)) = 0.65
//   primal: equality |0.6 − 1| / (1 + 1) = 0.2; x₀ ≥ 0.2 violated by 0.1 / (1 + 0.2) = 0.0833…
//   dual: 0.25 / (1 + 0.75) = 1/7
//   complementarity: |−0.25·(−0.1)| / (1 + 0.25·0.2) = 0.0238…, |0.75·0.2| / (1 + 0.75·0.5) = 0.10909…
TEST(QpKktIndependent, ResidualsAreTheDocumentedFormulasWorkedByHand) {
  QpProblem p;
  p.hessian = (Eigen::Matrix2d() << 2, 0, 0, 4).finished();
  p.linear = Eigen::Vector2d(-2, -4);
  p.equality_matrix = (Eigen::MatrixXd(1, 2) << 1, 1).finished();
  p.equality_rhs = Eigen::VectorXd::Constant(1, 1.0);
  p.inequality_matrix = (Eigen::Matrix2d() << 1, 0, 0, 1).finished();
  p.inequality_rhs = Eigen::Vector2d(0.2, 0.3);
  const Eigen::VectorXd x = Eigen::Vector2d(0.1, 0.5);
  const Eigen::VectorXd nu = Eigen::VectorXd::Constant(1, 0.5);
  const Eigen::VectorXd lambda = Eigen::Vector2d(-0.25, 0.75);
  for (bool factor : {false, true}) {
    QpProblem q = p;
    if (factor) {
      q.hessian_factor = (Eigen::Matrix2d() << std::sqrt(2.0), 0, 0, 2).finished();
      q.hessian.resize(0, 0);
    }
    const KktResiduals k = kkt_residuals(q, x, nu, lambda);
    EXPECT_NEAR(k.stationarity, 0.65, 1e-15) << factor;
    EXPECT_NEAR(k.primal, 0.2, 1e-15) << factor;
    EXPECT_NEAR(k.dual, 1.0 / 7.0, 1e-15) << factor;
    EXPECT_NEAR(k.complementarity, 0.15 / 1.375, 1e-15) << factor;
    // The equality met exactly (0.1 + 0.9 = 1 in binary too), so the primal residual is the
    // inequality's alone: x₀ ≥ 0.2 violated by 0.1, over 1 + max(0.2, 0.1).
    const KktResiduals e = kkt_residuals(q, Eigen::Vector2d(0.1, 0.9), nu, lambda);
    EXPECT_NEAR(e.primal, 0.1 / 1.2, 1e-15) << factor;
  }
  // The true solution: x = (1/3, 2/3) (unconstrained minimum (1, 1) projected onto x₀ + x₁ = 1
  // under H: stationarity 2x₀ − 2 = 4x₁ − 4 = ν), both inequalities slack, ν = −4/3.
  QpSolver solver;
  const QpResult r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::kSolved);
  EXPECT_NEAR(r.x[0], 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(r.x[1], 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(r.equality_multipliers[0], -4.0 / 3.0, 1e-13);
  EXPECT_TRUE(r.active_set.empty());
  // A bound that binds: x₁ ≥ 0.8 forces x = (0.2, 0.8) (x₀ ≥ 0.1 stays slack); stationarity gives
  // ν = 2·0.2 − 2 = −1.6 and λ₁ = 4·0.8 − 4 − ν = 0.8.
  p.inequality_rhs = Eigen::Vector2d(0.1, 0.8);
  const QpResult b = solver.solve(p);
  ASSERT_EQ(b.status, QpStatus::kSolved);
  EXPECT_NEAR(b.x[0], 0.2, 1e-14);
  EXPECT_NEAR(b.x[1], 0.8, 1e-14);
  EXPECT_NEAR(b.equality_multipliers[0], -1.6, 1e-13);
  EXPECT_NEAR(b.inequality_multipliers[1], 0.8, 1e-13);
  EXPECT_EQ(b.active_set, std::vector<int>{1});
  // What the solver reports is what the hand formulas give at its own answer.
  EXPECT_LE(b.kkt.stationarity, 1e-14);
  EXPECT_LE(b.kkt.primal, 1e-14);
}

}  // namespace
}  // namespace legtune::qp
