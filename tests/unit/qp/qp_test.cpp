#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>

#include "legtune/qp/qp.hpp"
#include "qp_problems.hpp"

namespace legtune::qp {
namespace {

using test::KnownProblem;
using test::make_known_problem;
using test::make_stance_like_problem;
using test::random_factor;
using test::random_subset;
using test::Rng;

constexpr double kKktTolerance = 1e-9;

void expect_kkt(const QpResult& r, double tolerance = kKktTolerance) {
  EXPECT_LE(r.kkt.stationarity, tolerance);
  EXPECT_LE(r.kkt.primal, tolerance);
  EXPECT_LE(r.kkt.dual, tolerance);
  EXPECT_LE(r.kkt.complementarity, tolerance);
}

double max_abs_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>();
}

QpProblem with_dense_hessian(QpProblem p) {
  p.hessian = p.hessian_factor.transpose() * p.hessian_factor;
  p.hessian_factor.resize(0, 0);
  return p;
}

TEST(QpSolver, UnconstrainedMinimumIsMinusHInverseG) {
  Rng rng(1);
  QpProblem p;
  p.hessian_factor = random_factor(rng, 6, 40);
  p.linear = rng.normal_vector(6);
  const Eigen::MatrixXd h = p.hessian_factor.transpose() * p.hessian_factor;
  const Eigen::VectorXd expected = -h.llt().solve(p.linear);
  QpSolver solver;
  const QpResult r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  EXPECT_LT(max_abs_diff(r.x, expected), 1e-12);
  EXPECT_TRUE(r.active_set.empty());
  EXPECT_EQ(r.iterations, 0);
  EXPECT_NEAR(r.objective, 0.5 * expected.dot(h * expected) + p.linear.dot(expected), 1e-12);
  expect_kkt(r);
}

TEST(QpSolver, EqualityOnlyMatchesKktSystem) {
  Rng rng(2);
  const KnownProblem k = make_known_problem(rng, random_factor(rng, 8, 50), 3, 0, {}, {});
  QpSolver solver;
  const QpResult r = solver.solve(k.problem);
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  EXPECT_LT(max_abs_diff(r.x, k.x), 1e-10);
  EXPECT_LT(max_abs_diff(r.equality_multipliers, k.nu), 1e-9);
  expect_kkt(r);
}

TEST(QpSolver, RecoversConstructedSolutionActiveSetAndMultipliers) {
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 10;
    const int m_in = 40;
    const auto tight = random_subset(rng, m_in, 1 + trial % 7);
    std::vector<double> multipliers;
    for (size_t j = 0; j < tight.size(); ++j) multipliers.push_back(rng.uniform(0.5, 3.0));
    const KnownProblem k =
        make_known_problem(rng, random_factor(rng, n, 60), trial % 3, m_in, tight, multipliers);
    QpSolver solver;
    const QpResult r = solver.solve(k.problem);
    ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
    EXPECT_LT(max_abs_diff(r.x, k.x), 1e-9) << "trial " << trial;
    EXPECT_LT(max_abs_diff(r.inequality_multipliers, k.lambda), 1e-8) << "trial " << trial;
    EXPECT_LT(max_abs_diff(r.equality_multipliers, k.nu), 1e-8) << "trial " << trial;
    EXPECT_EQ(r.active_set, k.tight) << "trial " << trial;
    const Eigen::MatrixXd h = k.problem.hessian_factor.transpose() * k.problem.hessian_factor;
    EXPECT_NEAR(r.objective, 0.5 * k.x.dot(h * k.x) + k.problem.linear.dot(k.x), 1e-9);
    EXPECT_GT(r.solve_time_s, 0.0);
    expect_kkt(r);
    // Warm-started from the known active set (with the equalities present): no iteration.
    const QpResult warm = solver.solve(k.problem, k.tight);
    ASSERT_EQ(warm.status, QpStatus::kSolved) << warm.message;
    EXPECT_EQ(warm.iterations, 0) << "trial " << trial;
    EXPECT_LT(max_abs_diff(warm.x, k.x), 1e-9) << "trial " << trial;
  }
}

TEST(QpSolver, DegenerateTightConstraintsWithZeroMultipliers) {
  Rng rng(4);
  const int n = 8;
  const int m_in = 30;
  // Five tight constraints: two carry the solution, three are tight with zero multiplier.
  const std::vector<int> tight{2, 5, 11, 17, 23};
  const std::vector<double> multipliers{1.5, 0.0, 2.0, 0.0, 0.0};
  const KnownProblem k =
      make_known_problem(rng, random_factor(rng, n, 60), 0, m_in, tight, multipliers);
  QpSolver solver;
  const QpResult r = solver.solve(k.problem);
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  EXPECT_LT(max_abs_diff(r.x, k.x), 1e-9);
  EXPECT_LT(max_abs_diff(r.inequality_multipliers, k.lambda), 1e-8);
  // The active set must contain the constraints with positive multipliers and nothing slack.
  for (int i : {2, 11}) EXPECT_TRUE(std::ranges::count(r.active_set, i) == 1) << i;
  for (int i : r.active_set) EXPECT_TRUE(std::ranges::count(tight, i) == 1) << i;
  expect_kkt(r);
}

TEST(QpSolver, RedundantDuplicatedAndScaledRows) {
  Rng rng(5);
  const int n = 8;
  const int m_in = 20;
  const std::vector<int> tight{1, 4, 9};
  const std::vector<double> multipliers{1.0, 2.0, 0.7};
  KnownProblem k = make_known_problem(rng, random_factor(rng, n, 60), 1, m_in, tight, multipliers);
  // Append: an exact duplicate of row 1, twice row 4, and a duplicate of the equality.
  auto& p = k.problem;
  Eigen::MatrixXd a(m_in + 2, n);
  a << p.inequality_matrix, p.inequality_matrix.row(1), 2.0 * p.inequality_matrix.row(4);
  Eigen::VectorXd b(m_in + 2);
  b << p.inequality_rhs, p.inequality_rhs[1], 2.0 * p.inequality_rhs[4];
  p.inequality_matrix = a;
  p.inequality_rhs = b;
  Eigen::MatrixXd e(2, n);
  e << p.equality_matrix, p.equality_matrix;
  p.equality_matrix = e;
  p.equality_rhs = Eigen::Vector2d(p.equality_rhs[0], p.equality_rhs[0]);
  QpSolver solver;
  const QpResult r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  EXPECT_LT(max_abs_diff(r.x, k.x), 1e-9);
  const auto& lam = r.inequality_multipliers;
  // The multipliers of a duplicated constraint are not unique; their effective sum is.
  EXPECT_NEAR(lam[1] + lam[m_in], 1.0, 1e-8);
  EXPECT_NEAR(lam[4] + 2.0 * lam[m_in + 1], 2.0, 1e-8);
  EXPECT_NEAR(lam[9], 0.7, 1e-8);
  EXPECT_NEAR(r.equality_multipliers.sum(), k.nu[0], 1e-8);
  expect_kkt(r);
}

TEST(QpSolver, ContradictoryBoundsAreInfeasible) {
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = Eigen::Vector2d(1.0, -1.0);
  p.inequality_matrix.resize(3, 2);
  p.inequality_matrix << 1, 0,  // x0 ≥ 1
      -1, 0,                    // x0 ≤ 0
      0, 1;                     // x1 ≥ −5
  p.inequality_rhs = Eigen::Vector3d(1.0, 0.0, -5.0);
  QpSolver solver;
  const QpResult r = solver.solve(p);
  EXPECT_EQ(r.status, QpStatus::kInfeasible) << r.message;
  EXPECT_FALSE(r.message.empty());
}

TEST(QpSolver, InfeasibleAmongManyConstraintsIsDetected) {
  Rng rng(6);
  // A feasible random problem plus a constraint contradicting two combined others.
  KnownProblem k = make_known_problem(rng, random_factor(rng, 10, 50), 0, 40, {3, 7}, {1.0, 1.0});
  auto& p = k.problem;
  Eigen::MatrixXd a(41, 10);
  a << p.inequality_matrix, -(p.inequality_matrix.row(3) + p.inequality_matrix.row(7));
  Eigen::VectorXd b(41);
  b << p.inequality_rhs, -(p.inequality_rhs[3] + p.inequality_rhs[7]) + 0.5;
  p.inequality_matrix = a;
  p.inequality_rhs = b;
  QpSolver solver;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
}

TEST(QpSolver, InconsistentEqualitiesAreInfeasible) {
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = Eigen::Vector2d::Zero();
  p.equality_matrix.resize(2, 2);
  p.equality_matrix << 1, 1, 2, 2;  // x0 + x1 = 1 and 2x0 + 2x1 = 3
  p.equality_rhs = Eigen::Vector2d(1.0, 3.0);
  QpSolver solver;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
  p.equality_rhs[1] = 2.0;  // consistent duplicate: fine
  const QpResult r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  EXPECT_NEAR(r.x[0], 0.5, 1e-12);
  EXPECT_NEAR(r.x[1], 0.5, 1e-12);
}

TEST(QpSolver, EqualityContradictingInequalityIsInfeasible) {
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = Eigen::Vector2d::Zero();
  p.equality_matrix = Eigen::RowVector2d(1.0, 0.0);
  p.equality_rhs = Eigen::VectorXd::Constant(1, 2.0);  // x0 = 2
  p.inequality_matrix = Eigen::RowVector2d(-1.0, 0.0);
  p.inequality_rhs = Eigen::VectorXd::Constant(1, -1.0);  // x0 ≤ 1
  QpSolver solver;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
}

QpProblem small_valid_problem() {
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = Eigen::Vector2d(1.0, 1.0);
  p.inequality_matrix = Eigen::Matrix2d::Identity();
  p.inequality_rhs = Eigen::Vector2d(0.0, 0.0);
  return p;
}

void expect_invalid(const QpProblem& p, std::string_view needle, std::span<const int> warm = {}) {
  QpSolver solver;
  const QpResult r = solver.solve(p, warm);
  EXPECT_EQ(r.status, QpStatus::kInvalidInput) << r.message;
  EXPECT_NE(r.message.find(needle), std::string_view::npos) << r.message;
}

TEST(QpSolver, InvalidInputIsAStatusWithAMessage) {
  ASSERT_EQ(QpSolver().solve(small_valid_problem()).status, QpStatus::kSolved);
  {
    QpProblem p = small_valid_problem();
    p.linear.resize(0);
    expect_invalid(p, "no variables");
  }
  {
    QpProblem p = small_valid_problem();
    p.hessian_factor = Eigen::Matrix2d::Identity();
    expect_invalid(p, "exactly one");
  }
  {
    QpProblem p = small_valid_problem();
    p.hessian.resize(0, 0);
    expect_invalid(p, "exactly one");
  }
  {
    QpProblem p = small_valid_problem();
    p.hessian = Eigen::Matrix3d::Identity();
    expect_invalid(p, "hessian is not n×n");
  }
  {
    QpProblem p = small_valid_problem();
    p.inequality_rhs = Eigen::Vector3d::Zero();
    expect_invalid(p, "inequality_matrix");
  }
  {
    QpProblem p = small_valid_problem();
    p.equality_matrix = Eigen::Matrix3d::Identity();
    p.equality_rhs = Eigen::Vector3d::Zero();
    expect_invalid(p, "equality_matrix");
  }
  {
    QpProblem p = small_valid_problem();
    p.linear[1] = std::nan("");
    expect_invalid(p, "NaN");
  }
  {
    QpProblem p = small_valid_problem();
    p.inequality_matrix(0, 1) = std::numeric_limits<double>::infinity();
    expect_invalid(p, "NaN");
  }
  {
    QpProblem p = small_valid_problem();
    p.hessian(0, 1) = 0.5;  // not symmetric
    expect_invalid(p, "not symmetric");
  }
  {
    QpProblem p = small_valid_problem();
    p.hessian << 1, 2, 2, 1;  // indefinite
    expect_invalid(p, "not positive definite");
  }
  {
    QpProblem p = small_valid_problem();
    p.hessian << 1, 1, 1, 1;  // singular
    expect_invalid(p, "not positive definite");
  }
  {
    QpProblem p = small_valid_problem();
    p.hessian.resize(0, 0);
    p.hessian_factor.resize(2, 2);
    p.hessian_factor << 1, 0, 0, 0;  // singular R
    expect_invalid(p, "singular");
  }
  {
    QpProblem p = small_valid_problem();
    p.hessian.resize(0, 0);
    p.hessian_factor.resize(2, 2);
    p.hessian_factor << 1, 0, 0.1, 1;  // not upper triangular
    expect_invalid(p, "below the diagonal");
  }
  {
    const int warm[] = {0, 2};
    expect_invalid(small_valid_problem(), "warm_active_set", warm);
  }
}

TEST(QpSolver, FactorAndDenseHessianGiveTheSameSolution) {
  Rng rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const QpProblem with_factor = make_stance_like_problem(rng);
    const QpProblem dense = with_dense_hessian(with_factor);
    QpSolver solver;
    const QpResult a = solver.solve(with_factor);
    const QpResult b = solver.solve(dense);
    ASSERT_EQ(a.status, QpStatus::kSolved) << a.message;
    ASSERT_EQ(b.status, QpStatus::kSolved) << b.message;
    EXPECT_EQ(a.active_set, b.active_set);
    EXPECT_LT(max_abs_diff(a.x, b.x), 1e-8 * (1.0 + a.x.lpNorm<Eigen::Infinity>()));
    EXPECT_LT(max_abs_diff(a.inequality_multipliers, b.inequality_multipliers),
              1e-8 * (1.0 + a.inequality_multipliers.lpNorm<Eigen::Infinity>()));
    EXPECT_NEAR(a.objective, b.objective, 1e-9 * (1.0 + std::abs(a.objective)));
    expect_kkt(a);
    expect_kkt(b);
  }
}

TEST(QpSolver, WarmStartFromTheSolutionNeedsNoIterations) {
  Rng rng(8);
  const QpProblem p = make_stance_like_problem(rng);
  QpSolver solver;
  const QpResult cold = solver.solve(p);
  ASSERT_EQ(cold.status, QpStatus::kSolved) << cold.message;
  ASSERT_FALSE(cold.active_set.empty());
  const QpResult warm = solver.solve(p, cold.active_set);
  ASSERT_EQ(warm.status, QpStatus::kSolved) << warm.message;
  EXPECT_EQ(warm.iterations, 0);
  EXPECT_EQ(warm.warm_start_kept, static_cast<int>(cold.active_set.size()));
  EXPECT_EQ(warm.active_set, cold.active_set);
  EXPECT_LT(max_abs_diff(warm.x, cold.x), 1e-10 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()));
  expect_kkt(warm);
}

TEST(QpSolver, WarmStartAfterAChangeIsNoSlowerAndAgrees) {
  Rng rng(9);
  int cold_total = 0;
  int warm_total = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Rng copy = rng;  // same data, torque scaled by 5 %, as a tuning change would
    const QpProblem before = make_stance_like_problem(rng, 1.0);
    const QpProblem after = make_stance_like_problem(copy, 1.05);
    QpSolver solver;
    const QpResult first = solver.solve(before);
    const QpResult cold = solver.solve(after);
    const QpResult warm = solver.solve(after, first.active_set);
    ASSERT_EQ(cold.status, QpStatus::kSolved) << cold.message;
    ASSERT_EQ(warm.status, QpStatus::kSolved) << warm.message;
    EXPECT_LE(warm.iterations, cold.iterations) << "trial " << trial;
    EXPECT_EQ(warm.active_set, cold.active_set);
    EXPECT_LT(max_abs_diff(warm.x, cold.x), 1e-9 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()));
    expect_kkt(warm);
    cold_total += cold.iterations;
    warm_total += warm.iterations;
  }
  EXPECT_LT(warm_total, cold_total);
}

TEST(QpSolver, BadWarmStartStillReachesTheSolution) {
  Rng rng(10);
  const std::vector<int> tight{0, 3, 8};
  const KnownProblem k =
      make_known_problem(rng, random_factor(rng, 10, 50), 0, 40, tight, {1.0, 0.5, 2.0});
  // Slack constraints (would get negative multipliers), a duplicate and a right one.
  const int warm[] = {5, 5, 12, 3, 20, 31, 33, 35, 37, 39, 1, 2};
  QpSolver solver;
  const QpResult r = solver.solve(k.problem, warm);
  ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
  EXPECT_LT(max_abs_diff(r.x, k.x), 1e-9);
  EXPECT_EQ(r.active_set, tight);
  EXPECT_LE(r.warm_start_kept, 10);  // at most n independent ones
  expect_kkt(r);
}

TEST(QpSolver, IterationLimitIsAStatus) {
  Rng rng(11);
  const QpProblem p = make_stance_like_problem(rng);
  QpSolver solver(QpSettings{.max_iterations = 1});
  const QpResult r = solver.solve(p);
  EXPECT_EQ(r.status, QpStatus::kIterationLimit);
  EXPECT_EQ(r.iterations, 1);
}

// Seeded random problems of the sizes the fits use; CI may raise the count.
void check_random_problems(int n, int m_in, int count, std::uint64_t seed, double spread = 100.0) {
  Rng rng(seed);
  QpSolver solver;
  QpResult r;
  for (int trial = 0; trial < count; ++trial) {
    const QpProblem p = test::make_random_feasible_problem(rng, n, m_in, spread, trial % 4 == 0);
    solver.solve(p, r);
    ASSERT_EQ(r.status, QpStatus::kSolved) << "trial " << trial << ": " << r.message;
    expect_kkt(r);
    const KktResiduals recomputed =
        kkt_residuals(p, r.x, r.equality_multipliers, r.inequality_multipliers);
    EXPECT_EQ(recomputed.stationarity, r.kkt.stationarity);
  }
}

TEST(QpSolver, RandomProblems15By150MeetKktTolerance) {
  check_random_problems(15, 150, 100, 12);
}
TEST(QpSolver, RandomProblems20By200MeetKktTolerance) {
  check_random_problems(20, 200, 100, 13);
}
// cond(H) ≈ 1e8: the monomial-basis conditioning docs/fitting.md measures.
TEST(QpSolver, IllConditionedRandomProblemsMeetKktTolerance) {
  check_random_problems(15, 150, 50, 15, 1e4);
}

TEST(QpSolver, StanceLikeProblemsMeetKktTolerance) {
  Rng rng(14);
  QpSolver solver;
  for (int trial = 0; trial < 20; ++trial) {
    const QpResult r = solver.solve(make_stance_like_problem(rng, rng.uniform(0.5, 2.0)));
    ASSERT_EQ(r.status, QpStatus::kSolved) << r.message;
    EXPECT_GE(r.active_set.size(), 1u);
    expect_kkt(r);
  }
}

TEST(QpSolver, StatusNames) {
  EXPECT_EQ(to_string(QpStatus::kSolved), "solved");
  EXPECT_EQ(to_string(QpStatus::kInfeasible), "infeasible");
  EXPECT_EQ(to_string(QpStatus::kIterationLimit), "iteration_limit");
  EXPECT_EQ(to_string(QpStatus::kInvalidInput), "invalid_input");
  EXPECT_EQ(to_string(QpStatus::kNotRun), "not_run");
}

TEST(QpSolver, AResultThatHasNotRunSaysSo) {
  EXPECT_EQ(QpResult{}.status, QpStatus::kNotRun);
  // An invalid problem is reported as such, not left at "not run".
  QpSolver solver;
  QpProblem bad;
  bad.hessian = Eigen::MatrixXd::Identity(2, 2);
  bad.linear = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(solver.solve(bad).status, QpStatus::kInvalidInput);
}

}  // namespace
}  // namespace legtune::qp
