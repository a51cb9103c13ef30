#include "legtune/data/resample.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <cmath>
#include <string>
#include <vector>

#include "legtune/core/error.hpp"
#include "legtune/core/phase.hpp"

namespace legtune::data {
namespace {

using Index = Eigen::Index;

void check_samples(std::span<const double> phase, Index rows, ResampleScheme scheme) {
  const std::string where = "resample_to_phase_grid";
  if (static_cast<Index>(phase.size()) != rows) {
    throw_unexpected(where, "values", std::to_string(phase.size()) + " rows", std::to_string(rows));
  }
  if (phase.size() < 4) {
    throw_unexpected(where, "phase", "at least 4 samples", std::to_string(phase.size()));
  }
  for (std::size_t i = 0; i < phase.size(); ++i) {
    if (!(phase[i] >= 0.0 && phase[i] < 1.0)) {
      throw_unexpected(where, "phase", "a phase in [0, 1)", format_number(phase[i]));
    }
    if (i > 0 && !(phase[i] > phase[i - 1])) {
      throw_unexpected(where, "phase", "strictly increasing phases", format_number(phase[i]));
    }
  }
  if (scheme == ResampleScheme::kNotAKnotCubicSpline &&
      (phase.front() > kPhaseGridTolerance ||
       phase.back() < phase_at(kPhasePoints - 1) - kPhaseGridTolerance)) {
    throw_unexpected(where, "phase",
                     "samples covering [0, 149/150] within " + format_number(kPhaseGridTolerance) +
                         " (a motion is not periodic; add the first and last samples)",
                     "[" + format_number(phase.front()) + ", " + format_number(phase.back()) + "]");
  }
}

/// Knot spacings: h[i] = x[i+1] − x[i]; for the periodic spline one more, wrapping to x[0] + 1.
std::vector<double> spacings(std::span<const double> x, bool periodic) {
  std::vector<double> h;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) h.push_back(x[i + 1] - x[i]);
  if (periodic) h.push_back(x[0] + 1.0 - x.back());
  return h;
}

/// Second derivatives M at the knots: continuity of the first derivative at every interior knot
/// (every knot when periodic); not-a-knot rows make the third derivative continuous at x[1] and
/// x[n−2]. The matrix depends only on the phases, so all columns share one factorization.
Eigen::MatrixXd second_derivatives(const std::vector<double>& h,
                                   const Eigen::Ref<const Eigen::MatrixXd>& y, bool periodic) {
  const Index n = y.rows();
  const auto wrap = [n](Index i) { return (i + n) % n; };
  std::vector<Eigen::Triplet<double>> a;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, y.cols());
  const Index first = periodic ? 0 : 1, last = periodic ? n - 1 : n - 2;
  for (Index i = first; i <= last; ++i) {
    const double hp = h[static_cast<std::size_t>(wrap(i - 1))];
    const double hn = h[static_cast<std::size_t>(i)];
    a.emplace_back(i, wrap(i - 1), hp);
    a.emplace_back(i, i, 2.0 * (hp + hn));
    a.emplace_back(i, wrap(i + 1), hn);
    rhs.row(i) =
        6.0 * ((y.row(wrap(i + 1)) - y.row(i)) / hn - (y.row(i) - y.row(wrap(i - 1))) / hp);
  }
  if (!periodic) {
    a.emplace_back(0, 0, h[1]);
    a.emplace_back(0, 1, -(h[0] + h[1]));
    a.emplace_back(0, 2, h[0]);
    const auto m = static_cast<std::size_t>(n - 2);
    a.emplace_back(n - 1, n - 3, h[m]);
    a.emplace_back(n - 1, n - 2, -(h[m - 1] + h[m]));
    a.emplace_back(n - 1, n - 1, h[m - 1]);
  }
  Eigen::SparseMatrix<double> matrix(n, n);
  matrix.setFromTriplets(a.begin(), a.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(matrix);
  if (lu.info() != Eigen::Success) throw Error("resample_to_phase_grid: singular spline system");
  return lu.solve(rhs);
}

}  // namespace

ResampleScheme resample_scheme_for(Activity activity) {
  return activity == Activity::kWalk ? ResampleScheme::kPeriodicCubicSpline
                                     : ResampleScheme::kNotAKnotCubicSpline;
}

bool is_phase_grid(std::span<const double> phase) {
  if (phase.size() != kPhasePoints) return false;
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    if (!(std::abs(phase[k] - phase_at(k)) <= kPhaseGridTolerance)) return false;
  }
  return true;
}

Eigen::MatrixXd resample_to_phase_grid(std::span<const double> x,
                                       const Eigen::Ref<const Eigen::MatrixXd>& y,
                                       ResampleScheme scheme) {
  check_samples(x, y.rows(), scheme);
  if (is_phase_grid(x)) return y;  // already on the grid: copied, not recomputed
  const bool periodic = scheme == ResampleScheme::kPeriodicCubicSpline;
  const Index n = y.rows();
  const std::vector<double> h = spacings(x, periodic);
  const Eigen::MatrixXd m = second_derivatives(h, y, periodic);
  Eigen::MatrixXd out(static_cast<Index>(kPhasePoints), y.cols());
  Index known = 0;  // knots at or before the current grid phase
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    const double s = phase_at(k);
    while (known < n && x[static_cast<std::size_t>(known)] <= s) ++known;
    // Before the first sample a periodic stride is on its wrap segment from the last sample; the
    // non-periodic spline has a sample at 0 and uses its last polynomial up to the last sample.
    Index i = known == 0 ? n - 1 : known - 1;
    if (!periodic && i == n - 1) i = n - 2;
    const auto seg = static_cast<std::size_t>(i);
    const Index next = (i + 1) % n;
    const double t = known == 0 ? s + 1.0 - x[seg] : s - x[seg];
    const double hi = h[seg];
    // Polynomial form around the left knot: at t = 0 the sample comes back exactly.
    const auto yi = y.row(i), yn = y.row(next);
    const auto mi = m.row(i), mn = m.row(next);
    const Eigen::RowVectorXd slope = (yn - yi) / hi - hi * (2.0 * mi + mn) / 6.0;
    out.row(static_cast<Index>(k)) = yi + t * (slope + t * (0.5 * mi + t * (mn - mi) / (6.0 * hi)));
  }
  return out;
}

}  // namespace legtune::data
