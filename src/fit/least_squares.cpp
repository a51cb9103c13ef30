#include "legtune/fit/least_squares.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "legtune/core/gait_model.hpp"

namespace legtune::fit {

Eigen::VectorXd unit_column_scaling(const Eigen::MatrixXd& normal, double samples) {
  Eigen::VectorXd d(normal.rows());
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    const double mean_square = normal(i, i) / samples;
    d[i] = mean_square > 0.0 ? 1.0 / std::sqrt(mean_square) : 1.0;
  }
  return d;
}

void set_scaled_hessian(const Eigen::MatrixXd& normal, double samples,
                        const Eigen::VectorXd& scaling, double tikhonov, qp::QpProblem& problem) {
  Eigen::MatrixXd h = scaling.asDiagonal() * (normal / samples) * scaling.asDiagonal();
  h.diagonal().array() += tikhonov;
  const Eigen::LLT<Eigen::MatrixXd> llt(h);
  if (llt.info() == Eigen::Success) {
    problem.hessian.resize(0, 0);
    problem.hessian_factor = llt.matrixU();
  } else {
    problem.hessian_factor.resize(0, 0);
    problem.hessian = std::move(h);
  }
}

void set_scaled_linear(const Eigen::VectorXd& moment, double samples,
                       const Eigen::VectorXd& scaling, qp::QpProblem& problem) {
  problem.linear = -(scaling.array() * moment.array()).matrix() / samples;
}

SumsQuality quality_from_sums(const Eigen::MatrixXd& normal, const Eigen::VectorXd& moment,
                              double tau_sum, double tau2_sum, double samples,
                              const Eigen::VectorXd& c) {
  SumsQuality q;
  q.sse = std::max(0.0, c.dot(normal * c) - 2.0 * moment.dot(c) + tau2_sum);
  q.sst = tau2_sum - tau_sum * tau_sum / samples;
  return q;
}

Eigen::VectorXd solve_scaled(qp::QpSolver& solver, const qp::QpProblem& problem,
                             const Eigen::VectorXd& scaling, bool warm_start,
                             const std::vector<int>& previous_active_set, qp::QpResult& result) {
  // Copy first: previous_active_set may be result.active_set itself.
  const std::vector<int> warm = warm_start ? previous_active_set : std::vector<int>{};
  solver.solve(problem, result, warm);
  if (result.status != qp::QpStatus::kSolved) return {};
  return scaling.array() * result.x.array();
}

Eigen::VectorXd legendre_row(double x, int order) {
  double b[kMaxPolynomialOrder + 1];
  shifted_legendre(x, order, b);
  return Eigen::Map<Eigen::VectorXd>(b, order + 1);
}

std::vector<Eigen::MatrixXd> grid_bernstein_rows(int grid_points, int order) {
  // V (Bernstein basis at the abscissae u_i = i / order) maps Bernstein coefficients to values;
  // L maps Legendre coefficients to the same values, so V⁻¹L maps Legendre to Bernstein. V is the
  // same on every interval: factored once.
  const int n = order + 1;
  Eigen::MatrixXd v(n, n), l(n, n);
  double basis[kMaxPolynomialOrder + 1];
  for (int i = 0; i < n; ++i) {
    bernstein(order > 0 ? static_cast<double>(i) / order : 0.0, order, basis);
    v.row(i) = Eigen::Map<Eigen::RowVectorXd>(basis, n);
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(v);
  std::vector<Eigen::MatrixXd> out;
  out.reserve(static_cast<std::size_t>(std::max(0, grid_points - 1)));
  for (int g = 0; g + 1 < grid_points; ++g) {
    const double a = static_cast<double>(g) / (grid_points - 1);
    const double b = static_cast<double>(g + 1) / (grid_points - 1);
    for (int i = 0; i < n; ++i) {
      const double u = order > 0 ? static_cast<double>(i) / order : 0.0;
      shifted_legendre(a + (b - a) * u, order, basis);
      l.row(i) = Eigen::Map<Eigen::RowVectorXd>(basis, n);
    }
    out.push_back(lu.solve(l));
  }
  return out;
}

}  // namespace legtune::fit
