#pragma once
#include <chrono>
#include <vector>

#include <Eigen/Core>

#include "legtune/qp/qp.hpp"

// What the stance and sit-stand impedance fits share once their data are reduced to sums: the
// normal matrix G = Σ aaᵀ and moment m = Σ a·τ over N samples become a QP in column-scaled
// variables y (coefficients c = D·y, D the unit column scaling of G / N) with a Tikhonov term
// relative to that unit diagonal, handed to the solver as an upper Cholesky factor; the solve is
// timed and warm-started from the previous active set; and the fit quality comes from the same
// sums (SSE = cᵀGc − 2mᵀc + Στ²), never from the samples again.

namespace legtune::fit {

/// D with D_ii = 1 / √(G_ii / N) (1 where a column is empty), so D(G/N)D has a unit diagonal.
Eigen::VectorXd unit_column_scaling(const Eigen::MatrixXd& normal, double samples);

/// problem.hessian_factor = R with RᵀR = D(G/N)D + tikhonov·I. If the factorization fails the
/// matrix goes to problem.hessian instead (the solver then reports the problem as invalid).
void set_scaled_hessian(const Eigen::MatrixXd& normal, double samples,
                        const Eigen::VectorXd& scaling, double tikhonov, qp::QpProblem& problem);

/// problem.linear = −D·m / N.
void set_scaled_linear(const Eigen::VectorXd& moment, double samples,
                       const Eigen::VectorXd& scaling, qp::QpProblem& problem);

/// Fit quality from sums: SSE = cᵀGc − 2mᵀc + Στ² (clamped at 0), SST = Στ² − (Στ)² / N.
struct SumsQuality {
  double sse = 0.0, sst = 0.0;
  double vaf() const { return sst > 0.0 ? 1.0 - sse / sst : 0.0; }
};
SumsQuality quality_from_sums(const Eigen::MatrixXd& normal, const Eigen::VectorXd& moment,
                              double tau_sum, double tau2_sum, double samples,
                              const Eigen::VectorXd& coefficients);

/// Solves `problem`, warm-started from `previous_active_set` when `warm_start` is set (the rows
/// must mean the same constraints as when that set was found: each fit documents its row layout).
/// Returns the unscaled coefficients D·y when solved (empty otherwise).
Eigen::VectorXd solve_scaled(qp::QpSolver& solver, const qp::QpProblem& problem,
                             const Eigen::VectorXd& scaling, bool warm_start,
                             const std::vector<int>& previous_active_set, qp::QpResult& result);

/// φ(x): the shifted-Legendre basis P̃_0..P̃_order at x ∈ [0, 1], as a column.
Eigen::VectorXd legendre_row(double x, int order);

/// The Bernstein coefficients, on each interval [i/(m−1), (i+1)/(m−1)] of a uniform grid of m =
/// `grid_points` points, of a polynomial given by its shifted-Legendre coefficients c: row j of
/// matrix i times c is the j-th Bernstein coefficient (j = 0..order) on interval i. The end
/// coefficients are the values at the interval's ends; all coefficients ≥ 0 makes the polynomial
/// ≥ 0 on the whole interval (convex-hull property), which is how both impedance fits certify
/// their bounds between constraint grid points.
std::vector<Eigen::MatrixXd> grid_bernstein_rows(int grid_points, int order);

/// Seconds since `start` on the steady clock (every fit reports its solve time this way).
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace legtune::fit
