// An independent check: on small problems, enumerate every working set W of at most n
// inequalities, solve the KKT system with W tight, and keep the point that is primal feasible with
// non-negative multipliers. For a strictly convex QP that point is the unique optimum; when no
// subset yields one the problem is infeasible (a feasible strictly convex QP has an optimum whose
// active normals can be chosen linearly independent, so at most n of them).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <optional>

#include "legtune/qp/qp.hpp"
#include "qp_problems.hpp"

namespace legtune::qp {
namespace {

std::optional<Eigen::VectorXd> brute_force(const Eigen::MatrixXd& h, const Eigen::VectorXd& g,
                                           const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const auto n = static_cast<int>(g.size());
  const auto m = static_cast<int>(b.size());
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    std::vector<int> w;
    for (int i = 0; i < m; ++i)
      if (mask & (1u << i)) w.push_back(i);
    if (static_cast<int>(w.size()) > n) continue;
    const auto q = static_cast<int>(w.size());
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + q, n + q);
    Eigen::VectorXd rhs(n + q);
    kkt.topLeftCorner(n, n) = h;
    rhs.head(n) = -g;
    for (int k = 0; k < q; ++k) {
      kkt.block(0, n + k, n, 1) = -a.row(w[k]).transpose();
      kkt.block(n + k, 0, 1, n) = a.row(w[k]);
      rhs[n + k] = b[w[k]];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (!lu.isInvertible()) continue;  // dependent normals: another subset covers this point
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    if ((sol.tail(q).array() < -1e-10).any()) continue;
    if (((a * x - b).array() < -1e-10).any()) continue;
    return x;
  }
  return std::nullopt;
}

TEST(QpSolverBruteForce, AgreesWithEnumerationOfWorkingSets) {
  test::Rng rng(31);
  int infeasible = 0;
  int solved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 3;
    const int m = 6 + trial % 4;
    QpProblem p;
    p.hessian_factor = test::random_factor(rng, n, 3 * n);
    p.linear = 2.0 * rng.normal_vector(n);
    p.inequality_matrix = rng.normal_matrix(m, n);
    // Offsets of both signs: some problems are infeasible.
    p.inequality_rhs = rng.normal_vector(m) * 1.5;
    const Eigen::MatrixXd h = p.hessian_factor.transpose() * p.hessian_factor;
    const auto expected = brute_force(h, p.linear, p.inequality_matrix, p.inequality_rhs);
    QpSolver solver;
    const QpResult r = solver.solve(p);
    if (!expected) {
      EXPECT_EQ(r.status, QpStatus::kInfeasible) << "trial " << trial;
      ++infeasible;
      continue;
    }
    ASSERT_EQ(r.status, QpStatus::kSolved) << "trial " << trial << ": " << r.message;
    EXPECT_LT((r.x - *expected).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + expected->norm()))
        << "trial " << trial;
    ++solved;
  }
  // Both outcomes are exercised.
  EXPECT_GT(infeasible, 20);
  EXPECT_GT(solved, 20);
}

}  // namespace
}  // namespace legtune::qp
