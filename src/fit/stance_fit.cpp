#include "legtune/fit/stance_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "legtune/core/error.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/fit/least_squares.hpp"

namespace legtune::fit {

using data::angle_channel;
using data::Channel;
using data::Curve;
using data::Dataset;
using data::moment_channel;
using data::stride_velocity;
using data::StrideBlock;
using data::Trial;

namespace {

constexpr int kKinds = 3;  // coefficient blocks: K, P, B

int stance_points_of(double toe_off) {
  int n = 0;
  while (n < static_cast<int>(kPhasePoints) && phase_at(static_cast<std::size_t>(n)) < toe_off) ++n;
  return n;
}

Eigen::VectorXd monomial_row(double x, int order) {
  Eigen::VectorXd r(order + 1);
  r[0] = 1.0;
  for (int i = 1; i <= order; ++i) r[i] = r[i - 1] * x;
  return r;
}

/// Σ_k M_k ⊗ φ_k φ_kᵀ, M_k the 3×3 second moments of (−θ, 1, −θ̇) at sample k. Every block is
/// symmetric (φ_k φ_kᵀ is), so each block sums the upper triangle of φ_k φ_kᵀ only, all its entries
/// at once and one sample after another: the same sums, in the same order, as entry by entry.
Eigen::MatrixXd assemble_normal(const StanceStatistics& st, const Eigen::MatrixXd& basis) {
  const int n = static_cast<int>(basis.cols()), pairs = n * (n + 1) / 2;
  Eigen::MatrixXd products(pairs, st.stance_points);  // φ_i φ_j, i ≤ j, a column per sample
  for (int k = 0; k < st.stance_points; ++k) {
    for (int i = 0, p = 0; i < n; ++i) {
      for (int j = i; j < n; ++j, ++p) products(p, k) = basis(k, i) * basis(k, j);
    }
  }
  // M's upper triangle; −θ and −θ̇ enter as +θ, +θ̇ and the block is negated (exact).
  const Curve* moment[kKinds][kKinds] = {{&st.theta2, &st.theta, &st.theta_theta_dot},
                                         {nullptr, &st.count, &st.theta_dot},
                                         {nullptr, nullptr, &st.theta_dot2}};
  const double sign[kKinds][kKinds] = {{1, -1, 1}, {0, 1, -1}, {0, 0, 1}};
  constexpr int kMaxPairs = (kMaxPolynomialOrder + 1) * (kMaxPolynomialOrder + 2) / 2;
  Eigen::Array<double, Eigen::Dynamic, 1, 0, kMaxPairs, 1> sum(pairs);
  Eigen::MatrixXd g(kKinds * n, kKinds * n);
  for (int a = 0; a < kKinds; ++a) {
    for (int b = a; b < kKinds; ++b) {
      const Curve& m = *moment[a][b];
      sum.setZero();
      for (int k = 0; k < st.stance_points; ++k) sum += m[k] * products.col(k).array();
      for (int i = 0, p = 0; i < n; ++i) {
        for (int j = i; j < n; ++j, ++p) {
          const double v = sign[a][b] * sum[p];
          g(a * n + i, b * n + j) = g(a * n + j, b * n + i) = v;
          g(b * n + j, a * n + i) = g(b * n + i, a * n + j) = v;
        }
      }
    }
  }
  return g;
}

double condition_number(const Eigen::MatrixXd& symmetric) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(symmetric, Eigen::EigenvaluesOnly);
  const double lo = es.eigenvalues().minCoeff(), hi = es.eigenvalues().maxCoeff();
  return lo > 0.0 ? hi / lo : INFINITY;
}

void validate(const StanceFitSettings& s) {
  if (s.order < 0 || s.order > kMaxPolynomialOrder) {
    throw_out_of_bounds("stance fit settings", "order", s.order, 0, kMaxPolynomialOrder);
  }
  if (s.constraint_grid_points < 2 || s.constraint_grid_points > 2000) {
    throw_out_of_bounds("stance fit settings", "constraint_grid_points", s.constraint_grid_points,
                        2, 2000);
  }
  if (!(s.tikhonov >= 0.0 && s.tikhonov <= 1.0)) {
    throw_out_of_bounds("stance fit settings", "tikhonov", s.tikhonov, 0.0, 1.0);
  }
  if (!std::isfinite(s.max_damping_torque_Nm_kg)) {
    throw_out_of_bounds("stance fit settings", "max_damping_torque_Nm_kg",
                        s.max_damping_torque_Nm_kg, -INFINITY, INFINITY);
  }
  if (!(s.max_excluded_fraction >= 0.0 && s.max_excluded_fraction <= 1.0)) {
    throw_out_of_bounds("stance fit settings", "max_excluded_fraction", s.max_excluded_fraction,
                        0.0, 1.0);
  }
}

void validate(const StanceJointBounds& b) {
  const char* where = "stance bounds";
  if (!(b.stiffness_min_heel_strike_Nm_per_rad_kg > 0.0) ||
      !(b.stiffness_min_Nm_per_rad_kg > 0.0)) {
    throw_out_of_bounds(
        where, "stiffness_min_Nm_per_rad_kg (and heel strike)",
        std::min(b.stiffness_min_heel_strike_Nm_per_rad_kg, b.stiffness_min_Nm_per_rad_kg), 1e-12,
        INFINITY);
  }
  if (!(b.heel_strike_window_flat >= 0.0 && b.heel_strike_window_flat <= b.heel_strike_window_end &&
        b.heel_strike_window_end <= 1.0) &&
      !(b.heel_strike_window_flat == 0.0 && b.heel_strike_window_end == 0.0)) {
    throw_out_of_bounds(where, "heel_strike_window_flat", b.heel_strike_window_flat, 0.0,
                        b.heel_strike_window_end);
  }
  if (!(b.heel_strike_window_end >= 0.0 && b.heel_strike_window_end <= 1.0)) {
    throw_out_of_bounds(where, "heel_strike_window_end", b.heel_strike_window_end, 0.0, 1.0);
  }
  const double ceiling = b.stiffness_max_heel_strike_Nm_per_rad_kg;
  if (ceiling != 0.0 &&
      !(ceiling >= b.stiffness_min_heel_strike_Nm_per_rad_kg && ceiling < INFINITY))
    throw_out_of_bounds(where, "stiffness_max_heel_strike_Nm_per_rad_kg (0: none)", ceiling,
                        b.stiffness_min_heel_strike_Nm_per_rad_kg, INFINITY);
  if (!(b.damping_min_Nms_per_rad_kg <= b.damping_max_Nms_per_rad_kg)) {
    throw_out_of_bounds(where, "damping_min_Nms_per_rad_kg", b.damping_min_Nms_per_rad_kg,
                        -INFINITY, b.damping_max_Nms_per_rad_kg);
  }
  if (!(b.equilibrium_min_rad <= b.equilibrium_max_rad)) {
    throw_out_of_bounds(where, "equilibrium_min_rad", b.equilibrium_min_rad, -INFINITY,
                        b.equilibrium_max_rad);
  }
}

}  // namespace

std::string_view to_string(StanceFitStatus status) {
  switch (status) {
    case StanceFitStatus::kNotRun:
      return "not_run";
    case StanceFitStatus::kAccepted:
      return "accepted";
    case StanceFitStatus::kRejectedAccuracy:
      return "rejected_accuracy";
    case StanceFitStatus::kQpFailed:
      return "qp_failed";
  }
  return "?";
}

StanceStatistics stance_statistics(const StrideBlock& angle, const StrideBlock& velocity,
                                   const StrideBlock& moment, double toe_off_phase) {
  if (velocity.cols() != angle.cols() || moment.cols() != angle.cols() || angle.cols() == 0) {
    throw_unexpected("stance statistics", "strides",
                     std::to_string(angle.cols()) + " (> 0) in each block",
                     std::to_string(velocity.cols()) + " velocity, " +
                         std::to_string(moment.cols()) + " moment");
  }
  if (!(toe_off_phase > 0.0 && toe_off_phase < 1.0)) {
    throw_out_of_bounds("stance statistics", "toe_off_phase", toe_off_phase, 0.0, 1.0);
  }
  StanceStatistics s;
  s.toe_off_phase = toe_off_phase;
  s.stance_points = stance_points_of(toe_off_phase);
  const auto& q = angle.array();
  const auto& w = velocity.array();
  const auto& t = moment.array();
  s.count.setConstant(static_cast<double>(angle.cols()));
  s.theta = q.rowwise().sum();
  s.theta_dot = w.rowwise().sum();
  s.theta2 = (q * q).rowwise().sum();
  s.theta_theta_dot = (q * w).rowwise().sum();
  s.theta_dot2 = (w * w).rowwise().sum();
  s.tau = t.rowwise().sum();
  s.tau_theta = (t * q).rowwise().sum();
  s.tau_theta_dot = (t * w).rowwise().sum();
  s.tau2 = (t * t).rowwise().sum();
  return s;
}

StanceStatistics stance_statistics(const TrainingStrides& strides) {
  const double toe_off = strides.toe_off_phase.mean();
  if (!std::isfinite(toe_off))
    throw Error("stance statistics: the training strides have no toe-off phase");
  return stance_statistics(strides.angle, strides.velocity, strides.moment, toe_off);
}

void StanceStatistics::accumulate(const StanceStatistics& o, double sign) {
  count += sign * o.count;
  theta += sign * o.theta, theta_dot += sign * o.theta_dot;
  theta2 += sign * o.theta2, theta_theta_dot += sign * o.theta_theta_dot;
  theta_dot2 += sign * o.theta_dot2;
  tau += sign * o.tau, tau_theta += sign * o.tau_theta, tau_theta_dot += sign * o.tau_theta_dot;
  tau2 += sign * o.tau2;
}

namespace {

constexpr Eigen::Index kSamples = static_cast<Eigen::Index>(kPhasePoints);

/// A few consecutive strides of one trial: their angle, velocity and moment columns (each column
/// kSamples long, stored one after the other).
struct StrideGroup {
  const double *angle, *velocity, *moment;
  Eigen::Index strides;
};

/// Fixed-size rows [k, k + B) of the per-phase sums, kept in registers while a group's strides are
/// read: each sum is loaded and stored once per group instead of once per stride, and every stride
/// is still added in stride order (the same sums, rounded the same way, as stride by stride).
template <int B>
using SumRows = Eigen::Array<double, B, 1>;

template <int B>
SumRows<B> rows_of(const double* block, Eigen::Index stride, Eigen::Index k) {
  return Eigen::Map<const SumRows<B>>(block + stride * kSamples + k);
}

template <int B>
void add_angle_rows(const StrideGroup& g, Eigen::Index k, Curve& sum) {
  SumRows<B> acc = sum.segment<B>(k);
  for (Eigen::Index j = 0; j < g.strides; ++j) acc += rows_of<B>(g.angle, j, k);
  sum.segment<B>(k) = acc;
}

template <int B>
void add_product_rows(const StrideGroup& g, Eigen::Index k, StanceStatistics& s) {
  SumRows<B> sq = s.theta.segment<B>(k), sw = s.theta_dot.segment<B>(k), st = s.tau.segment<B>(k),
             sqq = s.theta2.segment<B>(k), sqw = s.theta_theta_dot.segment<B>(k),
             sww = s.theta_dot2.segment<B>(k), stq = s.tau_theta.segment<B>(k),
             stw = s.tau_theta_dot.segment<B>(k), stt = s.tau2.segment<B>(k);
  for (Eigen::Index j = 0; j < g.strides; ++j) {
    const SumRows<B> a = rows_of<B>(g.angle, j, k), v = rows_of<B>(g.velocity, j, k),
                     f = rows_of<B>(g.moment, j, k);
    sq += a, sw += v, st += f, sqq += a * a, sqw += a * v, sww += v * v;
    stq += f * a, stw += f * v, stt += f * f;
  }
  s.theta.segment<B>(k) = sq, s.theta_dot.segment<B>(k) = sw, s.tau.segment<B>(k) = st;
  s.theta2.segment<B>(k) = sqq, s.theta_theta_dot.segment<B>(k) = sqw;
  s.theta_dot2.segment<B>(k) = sww, s.tau_theta.segment<B>(k) = stq;
  s.tau_theta_dot.segment<B>(k) = stw, s.tau2.segment<B>(k) = stt;
}

/// Requests the cache lines of two address ranges a few at a time, spread over the work on the
/// group before them, so that the requests never queue up on the memory system at once.
struct Prefetch {
  const char *a, *b;
  std::size_t bytes = 0, done = 0;
  void step(std::size_t lines) {
    for (const std::size_t end = std::min(bytes, done + 64 * lines); done < end; done += 64) {
      __builtin_prefetch(a + done);
      __builtin_prefetch(b + done);
    }
  }
};

/// Every sum on the first `rows` samples (the stance samples, where the velocity was computed),
/// then θ alone on the others (the swing fit's mean trajectory).
void add_group_sums(const StrideGroup& g, int rows, StanceStatistics& s, Prefetch& next) {
  constexpr int kPair = 2;  // one SSE2 register; wider blocks run out of registers
  const std::size_t lines = next.bytes / 64 / (kSamples / kPair) + 1;
  Eigen::Index k = 0;
  for (; k + kPair <= rows; k += kPair) add_product_rows<kPair>(g, k, s), next.step(lines);
  if (k < rows) add_product_rows<1>(g, k++, s);
  for (; k + kPair <= kSamples; k += kPair) add_angle_rows<kPair>(g, k, s.theta), next.step(lines);
  if (k < kSamples) add_angle_rows<1>(g, k, s.theta);
  next.step(next.bytes / 64 + 1);
}

/// The group of strides after [.., from) of a joint's angle and moment: the next ones of this
/// trial, else the first ones of the trial read next (if any).
Prefetch group_after(const Trial& trial, Eigen::Index from, Eigen::Index group, Joint joint,
                     const Trial* following) {
  const Trial* t = &trial;
  if (from >= trial.channel(angle_channel(joint)).cols()) t = following, from = 0;
  if (t == nullptr) return {nullptr, nullptr};
  const StrideBlock &theta = t->channel(angle_channel(joint)),
                    &moment = t->channel(moment_channel(joint));
  const Eigen::Index n = std::min(group, theta.cols() - from);
  return {reinterpret_cast<const char*>(theta.col(from).data()),
          reinterpret_cast<const char*>(moment.col(from).data()),
          static_cast<std::size_t>(n * kSamples) * sizeof(double)};
}

/// stance_trajectory into `out` (zero sums), so that a vector of trajectories is filled in place;
/// `following`: the trial read after this one, whose first strides are requested at the end.
void add_trajectory(const Dataset& data, const Trial& trial, Joint joint, int product_rows,
                    StanceTrajectory& out, const Trial* following = nullptr) {
  out.subject_id = data.subjects().at(trial.subject).id;
  const Channel angle = angle_channel(joint);
  const StrideBlock& theta = trial.channel(angle);
  const StrideBlock& moment = trial.channel(moment_channel(joint));
  const int rows = std::clamp(product_rows, 0, static_cast<int>(kSamples));
  // A few strides at a time: their velocities (each once, on the rows the products use) stay in
  // L1, and the next group's columns are requested while this one is summed (the hardware
  // prefetcher alone leaves the sums waiting on memory at each group's first reads).
  constexpr Eigen::Index kGroup = 4;
  Eigen::Matrix<double, kSamples, kGroup> velocity;
  for (Eigen::Index j = 0; j < theta.cols(); j += kGroup) {
    const Eigen::Index n = std::min(kGroup, theta.cols() - j);
    Prefetch next = group_after(trial, j + n, kGroup, joint, following);
    for (Eigen::Index i = 0; i < n; ++i)
      stride_velocity(trial, angle, j + i, velocity.col(i), rows);
    add_group_sums({theta.col(j).data(), velocity.data(), moment.col(j).data(), n}, rows, out.sums,
                   next);
  }
  StanceStatistics& s = out.sums;
  out.strides = static_cast<double>(theta.cols());
  s.count.setConstant(out.strides);
  out.toe_off_sum = trial.toe_off_phase.sum();
  s.toe_off_phase = out.toe_off_sum / out.strides;
  s.stance_points = std::isfinite(s.toe_off_phase) ? stance_points_of(s.toe_off_phase) : 0;
}

}  // namespace

StanceTrajectory stance_trajectory(const Dataset& data, const Trial& trial, Joint joint,
                                   int product_rows) {
  StanceTrajectory out;
  add_trajectory(data, trial, joint, product_rows, out);
  return out;
}

std::vector<StanceTrajectory> stance_trajectories(const Dataset& data, const Task& task,
                                                  Joint joint, const TrainingSelection& selection) {
  const std::vector<const Trial*> trials = selected_trials(data, task, selection);
  // The products are needed on stance samples only: up to the latest toe-off of any stride, which
  // bounds the mean toe-off of every combination of these trajectories.
  double latest = 0.0;
  for (const Trial* t : trials) {
    for (Eigen::Index j = 0; j < t->toe_off_phase.size(); ++j)
      latest = std::isfinite(t->toe_off_phase[j]) ? std::max(latest, t->toe_off_phase[j]) : 1.0;
  }
  const int rows = stance_points_of(latest);
  std::vector<StanceTrajectory> out;
  out.reserve(trials.size());
  for (std::size_t i = 0; i < trials.size(); ++i) {
    add_trajectory(data, *trials[i], joint, rows, out.emplace_back(),
                   i + 1 < trials.size() ? trials[i + 1] : nullptr);
  }
  return out;
}

StanceStatistics combine_trajectories(const std::vector<StanceTrajectory>& trajectories,
                                      const std::vector<char>& kept, bool mean_of_subjects) {
  StanceStatistics out;
  double subjects = 0.0;
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    if (!(kept.empty() || kept[i])) continue;
    const StanceStatistics& t = trajectories[i].sums;
    if (!mean_of_subjects) {
      out.accumulate(t);
      continue;
    }
    // The subject's mean stride, summed here and divided below: one stride, the mean of means.
    const Eigen::ArrayXd n = t.count.array();
    out.theta.array() += t.theta.array() / n;
    out.theta_dot.array() += t.theta_dot.array() / n;
    out.tau.array() += t.tau.array() / n;
    subjects += 1.0;
  }
  if (mean_of_subjects) {
    out.theta /= subjects, out.theta_dot /= subjects, out.tau /= subjects;
    const auto q = out.theta.array(), v = out.theta_dot.array(), f = out.tau.array();
    out.count.setOnes();
    out.theta2 = q * q, out.theta_theta_dot = q * v, out.theta_dot2 = v * v;
    out.tau_theta = f * q, out.tau_theta_dot = f * v, out.tau2 = f * f;
  }
  return out;
}

StanceStatistics with_torque_offset(const StanceStatistics& st, const Curve& psi) {
  StanceStatistics s = st;
  const auto p = psi.array();
  s.tau2 = st.tau2.array() + 2.0 * p * st.tau.array() + p * p * st.count.array();
  s.tau = st.tau.array() + p * st.count.array();
  s.tau_theta = st.tau_theta.array() + p * st.theta.array();
  s.tau_theta_dot = st.tau_theta_dot.array() + p * st.theta_dot.array();
  return s;
}

double heel_strike_taper(const StanceJointBounds& b, double x) {
  const double flat = b.heel_strike_window_flat, end = b.heel_strike_window_end;
  if (end <= 0.0) return x <= 0.0 ? 1.0 : 0.0;
  return x <= flat ? 1.0 : x >= end ? 0.0 : 0.5 * (1.0 + std::cos(kPi * (x - flat) / (end - flat)));
}

StanceConstraintTables stance_constraint_tables(const StanceJointBounds& b, int points) {
  StanceConstraintTables t;
  t.stiffness_min.assign(static_cast<std::size_t>(points), b.stiffness_min_Nm_per_rad_kg);
  t.stiffness_min[0] = b.stiffness_min_heel_strike_Nm_per_rad_kg;
  for (int i = 1; i < points && b.heel_strike_window_end > 0.0; ++i) {
    const double x = static_cast<double>(i) / (points - 1);
    t.stiffness_min[static_cast<std::size_t>(i)] =
        b.stiffness_min_Nm_per_rad_kg +
        (b.stiffness_min_heel_strike_Nm_per_rad_kg - b.stiffness_min_Nm_per_rad_kg) *
            heel_strike_taper(b, x);
  }
  t.damping_min.assign(static_cast<std::size_t>(points), b.damping_min_Nms_per_rad_kg);
  t.damping_max.assign(static_cast<std::size_t>(points), b.damping_max_Nms_per_rad_kg);
  return t;
}

namespace {

/// Grid row `row` of `kind` at x (φ = φ(x)) into zeroed, unscaled rows.
void add_grid_row(StanceConstraint kind, double x, const Eigen::VectorXd& phi,
                  const StanceJointBounds& bounds, const StanceConstraintTables& tables, int row,
                  StanceConstraintRows& out) {
  const int n = static_cast<int>(phi.size());
  auto a = out.matrix.row(row);
  double rhs = 0.0;
  switch (kind) {
    case StanceConstraint::kStiffnessMin:
      a.segment(0, n) = phi.transpose();
      rhs = table_at(tables.stiffness_min, x);
      break;
    case StanceConstraint::kDampingMin:
      a.segment(2 * n, n) = phi.transpose();
      rhs = table_at(tables.damping_min, x);
      break;
    case StanceConstraint::kDampingMax:
      a.segment(2 * n, n) = -phi.transpose();
      rhs = -table_at(tables.damping_max, x);
      break;
    case StanceConstraint::kEquilibriumMin:
      a.segment(n, n) = phi.transpose();
      a.segment(0, n) = -bounds.equilibrium_min_rad * phi.transpose();
      break;
    case StanceConstraint::kEquilibriumMax:
      a.segment(n, n) = -phi.transpose();
      a.segment(0, n) = bounds.equilibrium_max_rad * phi.transpose();
      break;
  }
  out.rhs[row] = rhs;
}

/// The interior Bernstein rows after the grid rows. Between grid points every interior Bernstein
/// coefficient of K − K_min, B − B_min, B_max − B on the interval ≥ 0: with the grid-point rows
/// (the end coefficients) the bound holds on the whole interval (convex-hull property); the
/// bounds are linear on each interval, so their Bernstein coefficients are their values at the
/// interval's Bernstein abscissae.
void add_bernstein_rows(int m, int order, const StanceConstraintTables& tables,
                        StanceConstraintRows& out) {
  const int n = order + 1;
  const std::vector<Eigen::MatrixXd> intervals = grid_bernstein_rows(m, order);
  int row = kStanceConstraintKinds * m;
  for (int kind = 0; kind < 3; ++kind) {
    const std::vector<double>& t = kind == 0   ? tables.stiffness_min
                                   : kind == 1 ? tables.damping_min
                                               : tables.damping_max;
    const int block = kind == 0 ? 0 : 2 * n;
    const double sign = kind == 2 ? -1.0 : 1.0;
    for (int i = 0; i + 1 < m; ++i) {
      const double a = static_cast<double>(i) / (m - 1), b = static_cast<double>(i + 1) / (m - 1);
      for (int j = 1; j < order; ++j, ++row) {
        out.matrix.row(row).segment(block, n) =
            sign * intervals[static_cast<std::size_t>(i)].row(j);
        out.rhs[row] = sign * table_at(t, a + (b - a) * j / order);
      }
    }
  }
}

}  // namespace

bool StanceConstraintRows::built_for(const StanceFitSettings& s, const StanceJointBounds& b) const {
  return order == s.order && grid_points == s.constraint_grid_points &&
         between_grid_points == s.bound_between_grid_points && bounds == b;
}

int stance_constraint_row_count(const StanceFitSettings& s) {
  const int m = s.constraint_grid_points, interior = std::max(0, s.order - 1);
  return kStanceConstraintKinds * m + (s.bound_between_grid_points ? 3 * (m - 1) * interior : 0);
}

std::shared_ptr<const StanceConstraintRows> stance_constraint_rows(
    const StanceFitSettings& settings, const StanceJointBounds& bounds) {
  auto out = std::make_shared<StanceConstraintRows>();
  const int m = settings.constraint_grid_points, n = settings.order + 1;
  out->order = settings.order;
  out->grid_points = m;
  out->between_grid_points = settings.bound_between_grid_points;
  out->bounds = bounds;
  out->matrix.setZero(stance_constraint_row_count(settings), kKinds * n);
  out->rhs.resize(out->matrix.rows());
  const StanceConstraintTables tables = stance_constraint_tables(bounds, m);
  // The layout documented at StanceConstraint: block `kind` of m grid rows, then the Bernstein
  // rows.
  for (int i = 0; i < m; ++i) {
    const double x = static_cast<double>(i) / (m - 1);
    const Eigen::VectorXd phi = legendre_row(x, settings.order);
    for (int kind = 0; kind < kStanceConstraintKinds; ++kind)
      add_grid_row(static_cast<StanceConstraint>(kind), x, phi, bounds, tables, kind * m + i, *out);
  }
  if (settings.bound_between_grid_points) add_bernstein_rows(m, settings.order, tables, *out);
  return out;
}

namespace {

StanceTrajectory as_one_trajectory(StanceStatistics stats) {
  StanceTrajectory t;
  t.strides = stats.count.maxCoeff();
  t.toe_off_sum = stats.toe_off_phase * t.strides;
  t.sums = std::move(stats);
  return t;
}

}  // namespace

StanceFitCache::StanceFitCache(Joint joint, StanceStatistics stats,
                               const StanceFitSettings& settings)
    : StanceFitCache(joint, std::vector<StanceTrajectory>{as_one_trajectory(std::move(stats))},
                     settings) {}

StanceFitCache::StanceFitCache(Joint joint, std::vector<StanceTrajectory> trajectories,
                               const StanceFitSettings& settings, bool mean_of_subjects,
                               std::shared_ptr<const StanceConstraintRows> rows)
    : joint_(joint),
      settings_(settings),
      bounds_(settings.bounds[static_cast<std::size_t>(prosthesis_index(joint))]),
      trajectories_(std::move(trajectories)),
      kept_(trajectories_.size(), 1),
      mean_of_subjects_(mean_of_subjects),
      solver_(settings.qp) {
  validate(settings_);
  validate(bounds_);
  if (trajectories_.empty()) throw Error("stance fit: the training set has no trajectories");
  // The task's toe-off: the mean over all strides (pooled) or of the subjects' means.
  double toe_off = 0.0, strides = 0.0;
  for (const StanceTrajectory& t : trajectories_) {
    toe_off += mean_of_subjects_ ? t.toe_off_sum / t.strides : t.toe_off_sum;
    strides += mean_of_subjects_ ? 1.0 : t.strides;
  }
  toe_off /= strides;
  if (!(toe_off > 0.0 && toe_off < 1.0)) {
    throw_out_of_bounds("stance fit", "toe_off_phase (mean of the training strides)", toe_off, 0.0,
                        1.0);
  }
  stats_ = combined();
  stats_.toe_off_phase = toe_off;
  stats_.stance_points = stance_points_of(toe_off);
  full_stats_ = stats_;
  if (stats_.stance_points <= 0) throw Error("stance fit: the training set has no stance samples");
  offset_stats_ = stats_;
  const int n = settings_.order + 1;
  basis_.resize(stats_.stance_points, n);
  for (int k = 0; k < stats_.stance_points; ++k) {
    double phi[kMaxPolynomialOrder + 1];  // on the stack: one sample at a time, no allocation
    shifted_legendre(phase_at(static_cast<std::size_t>(k)) / stats_.toe_off_phase, settings_.order,
                     phi);
    basis_.row(k) = Eigen::Map<const Eigen::RowVectorXd>(phi, n);
  }
  sample_count_ = stats_.count.head(stats_.stance_points).sum();
  // The column scaling is that of every trajectory; leaving some out keeps it (a diagonal
  // preconditioner need not be exact) so the constraint rows never change with the data.
  normal_ = assemble_normal(stats_, basis_);
  scaling_ = unit_column_scaling(normal_, sample_count_);
  set_scaled_hessian(normal_, sample_count_, scaling_, settings_.tikhonov, problem_);
  rebuild_linear();
  measure_velocity_peaks();
  rebuild_constraints(std::move(rows));
}

StanceStatistics StanceFitCache::combined() const {
  StanceStatistics out = combine_trajectories(trajectories_, kept_, mean_of_subjects_);
  out.toe_off_phase = stats_.toe_off_phase;
  out.stance_points = stats_.stance_points;
  return out;
}

void StanceFitCache::rebuild_hessian() {
  normal_ = assemble_normal(stats_, basis_);
  sample_count_ = stats_.count.head(stats_.stance_points).sum();
  // Unit column scaling, then the Tikhonov term relative to that unit diagonal.
  set_scaled_hessian(normal_, sample_count_, scaling_, settings_.tikhonov, problem_);
}

Eigen::VectorXd StanceFitCache::moment_of(const StanceStatistics& st) const {
  const int n = settings_.order + 1;
  Eigen::VectorXd moment = Eigen::VectorXd::Zero(kKinds * n);
  for (int k = 0; k < st.stance_points; ++k) {
    const auto phi = basis_.row(k).transpose();
    moment.segment(0, n) -= st.tau_theta[k] * phi;
    moment.segment(n, n) += st.tau[k] * phi;
    moment.segment(2 * n, n) -= st.tau_theta_dot[k] * phi;
  }
  return moment;
}

Eigen::VectorXd StanceFitCache::offset_fit_on_mean_trajectory() const {
  // The kept strides' mean trajectory as a one-stride training set whose torque is the offset ψ.
  StanceStatistics mean = stats_;
  for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
    const double n = stats_.count[k];
    const double q = n > 0.0 ? stats_.theta[k] / n : 0.0,
                 v = n > 0.0 ? stats_.theta_dot[k] / n : 0.0;
    mean.count[k] = n > 0.0 ? 1.0 : 0.0;
    mean.theta[k] = q, mean.theta_dot[k] = v;
    mean.theta2[k] = q * q, mean.theta_theta_dot[k] = q * v, mean.theta_dot2[k] = v * v;
    mean.tau[k] = mean.tau_theta[k] = mean.tau_theta_dot[k] = mean.tau2[k] = 0.0;
  }
  mean = with_torque_offset(mean, offset_);
  const Eigen::MatrixXd g = assemble_normal(mean, basis_);
  const Eigen::VectorXd d = g.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  Eigen::MatrixXd scaled = d.asDiagonal() * g * d.asDiagonal();
  scaled.diagonal().array() += settings_.tikhonov;
  return d.asDiagonal() * scaled.ldlt().solve(d.asDiagonal() * moment_of(mean));
}

void StanceFitCache::rebuild_linear() {
  moment_ = moment_of(offset_stats_);  // Σ a·(τ + ψ): what the metrics judge
  if (!settings_.offset_on_mean_trajectory || offset_.isZero(0.0)) {
    set_scaled_linear(moment_, sample_count_, scaling_, problem_);
    return;
  }
  // The pooled fit of τ, shifted by the fit of ψ along the mean trajectory: the objective is the
  // pooled one of c − Δ, ½(c − Δ)ᵀG(c − Δ) − hᵀ(c − Δ), i.e. linear term h + GΔ (docs/fitting.md,
  // "Realized push-off").
  const Eigen::VectorXd delta = offset_fit_on_mean_trajectory();
  set_scaled_linear(moment_of(stats_) + normal_ * delta, sample_count_, scaling_, problem_);
}

int StanceFitCache::constraint_rows() const {
  return stance_constraint_row_count(settings_);
}

int StanceFitCache::static_torque_rows() const {
  return settings_.max_static_torque_error_Nm_kg > 0.0 ? 2 * full_stats_.stance_points : 0;
}

std::vector<int> StanceFitCache::stiffness_ceiling_samples() const {
  std::vector<int> out;
  if (!(bounds_.stiffness_max_heel_strike_Nm_per_rad_kg > 0.0)) return out;
  for (int k = 0; k < full_stats_.stance_points; ++k) {
    const double x = phase_at(static_cast<std::size_t>(k)) / full_stats_.toe_off_phase;
    if (heel_strike_taper(bounds_, x) > kStiffnessCeilingReleaseTaper) out.push_back(k);
  }
  return out;
}

void StanceFitCache::rebuild_constraints(std::shared_ptr<const StanceConstraintRows> rows) {
  if (!(rows && rows->built_for(settings_, bounds_)))
    rows = stance_constraint_rows(settings_, bounds_);
  const int nu = kKinds * (settings_.order + 1);
  problem_.equality_matrix.resize(0, nu);
  problem_.equality_rhs.resize(0);
  // In the scaled variables (coefficients = D·y): column j times D_j, once for all rows. The
  // unscaled rows are not kept: the scaling never changes after construction.
  problem_.inequality_matrix = rows->matrix * scaling_.asDiagonal();
  problem_.inequality_rhs = rows->rhs;
  cap_damping_torque();
  add_static_torque_band();
  add_stiffness_ceiling();
  solver_.reserve(nu, 0, static_cast<int>(problem_.inequality_matrix.rows()));
}

int StanceFitCache::append_inequality_rows(int rows) {
  const auto first = problem_.inequality_matrix.rows();
  problem_.inequality_matrix.conservativeResize(first + rows, Eigen::NoChange);
  problem_.inequality_matrix.bottomRows(rows).setZero();
  problem_.inequality_rhs.conservativeResize(first + rows);
  problem_.inequality_rhs.tail(rows).setZero();
  return static_cast<int>(first);
}

void StanceFitCache::add_stiffness_ceiling() {
  const std::vector<int> samples = stiffness_ceiling_samples();
  if (samples.empty()) return;
  const int n = settings_.order + 1, rows = static_cast<int>(samples.size());
  const int first = append_inequality_rows(rows);
  // −K(x) ≥ −ceiling / taper(x), in the scaled variables.
  for (int r = 0; r < rows; ++r) {
    const int k = samples[static_cast<std::size_t>(r)];
    const double x = phase_at(static_cast<std::size_t>(k)) / full_stats_.toe_off_phase;
    problem_.inequality_matrix.row(first + r).segment(0, n) =
        -basis_.row(k).cwiseProduct(scaling_.segment(0, n).transpose());
    problem_.inequality_rhs[first + r] =
        -bounds_.stiffness_max_heel_strike_Nm_per_rad_kg / heel_strike_taper(bounds_, x);
  }
}

void StanceFitCache::add_static_torque_band() {
  const int rows = static_torque_rows();
  if (rows == 0) return;
  const int n = settings_.order + 1, first = append_inequality_rows(rows);
  // Right after the shared rows (set_static_torque_band_rhs relies on it). Over every trajectory
  // (full_stats_), so the rows never change when some are left out. The held-still torque −K·θ̄ + P,
  // bounded above and below: (Kθ̄ − P) ≥ −τ̄ − band and (−Kθ̄ + P) ≥ τ̄ − band, in the scaled
  // variables.
  for (int k = 0; k < full_stats_.stance_points; ++k) {
    if (!(full_stats_.count[k] > 0.0)) continue;  // a zero row, always met
    const double theta = full_stats_.theta[k] / full_stats_.count[k];
    const Eigen::RowVectorXd phi = basis_.row(k);
    auto upper = problem_.inequality_matrix.row(first + 2 * k);
    upper.segment(0, n) = theta * phi.cwiseProduct(scaling_.segment(0, n).transpose());
    upper.segment(n, n) = -phi.cwiseProduct(scaling_.segment(n, n).transpose());
    problem_.inequality_matrix.row(first + 2 * k + 1) = -upper;
  }
  set_static_torque_band_rhs();
}

void StanceFitCache::set_static_torque_band_rhs() {
  if (static_torque_rows() == 0) return;
  const int first = constraint_rows();
  const double band = settings_.max_static_torque_error_Nm_kg;
  for (int k = 0; k < full_stats_.stance_points; ++k) {
    const bool sampled = full_stats_.count[k] > 0.0;
    const double tau = sampled ? full_stats_.tau[k] / full_stats_.count[k] + offset_[k] : 0.0;
    problem_.inequality_rhs[first + 2 * k] = sampled ? -tau - band : 0.0;
    problem_.inequality_rhs[first + 2 * k + 1] = sampled ? tau - band : 0.0;
  }
}

std::vector<double> StanceFitCache::damping_cap_table() const {
  const int m = settings_.constraint_grid_points;
  const StanceConstraintTables tables = stance_constraint_tables(bounds_, m);
  std::vector<double> cap = tables.damping_max;
  const double limit = settings_.max_damping_torque_Nm_kg;
  if (!(limit > 0.0)) return cap;
  for (int i = 0; i < m; ++i) {
    const double speed = velocity_peak_[static_cast<std::size_t>(i)];
    if (speed > 0.0) cap[i] = std::min(cap[i], limit / speed);
    cap[i] = std::max(cap[i], tables.damping_min[static_cast<std::size_t>(i)]);  // stays feasible
  }
  return cap;
}

void StanceFitCache::cap_damping_torque() {
  if (!(settings_.max_damping_torque_Nm_kg > 0.0)) return;
  // The cap is piecewise linear between grid points like the other tables: grid point i takes the
  // largest mean speed over both neighbouring intervals, so the interpolated cap is below
  // limit / |θ̄̇| at every sample, and the Bernstein rows carry it between grid points.
  const std::vector<double> cap = damping_cap_table();
  const int m = settings_.constraint_grid_points, order = settings_.order;
  const int kind = static_cast<int>(StanceConstraint::kDampingMax);
  for (int i = 0; i < m; ++i)
    problem_.inequality_rhs[kind * m + i] = -cap[static_cast<std::size_t>(i)];
  if (!settings_.bound_between_grid_points) return;
  int row = kStanceConstraintKinds * m + kind * (m - 1) * (order - 1);
  for (int i = 0; i + 1 < m; ++i) {
    const double a = static_cast<double>(i) / (m - 1), b = static_cast<double>(i + 1) / (m - 1);
    for (int j = 1; j < order; ++j, ++row)
      problem_.inequality_rhs[row] = -table_at(cap, a + (b - a) * j / order);
  }
}

void StanceFitCache::measure_velocity_peaks() {
  // Over all trajectories (full_stats_), so the rows never change when some are left out.
  const int m = settings_.constraint_grid_points;
  velocity_peak_.assign(static_cast<std::size_t>(m), 0.0);
  for (int k = 0; k < full_stats_.stance_points; ++k) {
    if (!(full_stats_.count[k] > 0.0)) continue;
    const double speed = std::abs(full_stats_.theta_dot[k] / full_stats_.count[k]);
    const double x = phase_at(static_cast<std::size_t>(k)) / full_stats_.toe_off_phase;
    const double at = x * (m - 1);  // in grid intervals: the sample lies in [⌊at⌋, ⌊at⌋ + 1]
    const int lo = static_cast<int>(std::floor(at));
    for (int i = std::max(0, lo - 1); i <= std::min(m - 1, lo + 2); ++i) {
      if (std::abs(at - i) < 1.0 + 1e-12)
        velocity_peak_[static_cast<std::size_t>(i)] =
            std::max(velocity_peak_[static_cast<std::size_t>(i)], speed);
    }
  }
}

void StanceFitCache::set_torque_offset(const Curve& offset) {
  if (!offset.allFinite()) throw Error("stance fit: the torque offset has NaN or Inf values");
  offset_ = offset;
  offset_stats_ = with_torque_offset(stats_, offset_);
  rebuild_linear();
  set_static_torque_band_rhs();
}

void StanceFitCache::set_bounds(const StanceJointBounds& bounds,
                                std::shared_ptr<const StanceConstraintRows> rows) {
  validate(bounds);
  bounds_ = bounds;
  rebuild_constraints(std::move(rows));
}

void StanceFitCache::keep_all() {
  if (std::all_of(kept_.begin(), kept_.end(), [](char k) { return k != 0; })) return;
  std::fill(kept_.begin(), kept_.end(), 1);
  stats_ = full_stats_;
  offset_stats_ = with_torque_offset(stats_, offset_);
  rebuild_hessian();
  rebuild_linear();
}

void StanceFitCache::leave_out(std::size_t i) {
  kept_[i] = 0;
  if (mean_of_subjects_) {
    stats_ = combined();
  } else {
    stats_.accumulate(trajectories_[i].sums, -1.0);  // pooled sums: leaving out is a subtraction
  }
  offset_stats_ = with_torque_offset(stats_, offset_);
  rebuild_hessian();
  rebuild_linear();
}

std::vector<double> StanceFitCache::trajectory_errors() const {
  const int ns = stats_.stance_points;
  const Eigen::ArrayXd k = (basis_ * result_.coefficients.stiffness).array();
  const Eigen::ArrayXd p = (basis_ * result_.coefficients.equilibrium_torque).array();
  const Eigen::ArrayXd b = (basis_ * result_.coefficients.damping).array();
  std::vector<double> out(trajectories_.size(), -1.0);
  for (std::size_t i = 0; i < trajectories_.size(); ++i) {
    if (!kept_[i]) continue;
    const StanceStatistics& t = trajectories_[i].sums;
    const Eigen::ArrayXd n = t.count.head(ns).array();
    const Eigen::ArrayXd ref = t.tau.head(ns).array() / n + offset_.head(ns).array();
    const Eigen::ArrayXd err =
        ref - (-k * (t.theta.head(ns).array() / n) + p - b * (t.theta_dot.head(ns).array() / n));
    const double range = ref.maxCoeff() - ref.minCoeff();
    out[i] = range > 0.0 ? 100.0 * std::sqrt(err.square().mean()) / range : INFINITY;
  }
  return out;
}

void StanceFitCache::solve_kept(bool warm_start) {
  const int n = settings_.order + 1;
  const Eigen::VectorXd coef =
      solve_scaled(solver_, problem_, scaling_, warm_start, result_.active_set, qp_result_);
  result_.iterations += qp_result_.iterations;
  result_.qp_status = qp_result_.status;
  result_.active_set = qp_result_.active_set;
  result_.kkt = qp_result_.kkt;
  if (qp_result_.status == qp::QpStatus::kSolved) {
    result_.coefficients = {coef.segment(0, n), coef.segment(n, n), coef.segment(2 * n, n)};
    compute_metrics();
  } else {
    result_.status = StanceFitStatus::kQpFailed;
    result_.reason =
        fmt::format("QP {} ({})", qp::to_string(qp_result_.status), qp_result_.message);
  }
}

const StanceFitResult& StanceFitCache::solve(bool warm_start) {
  const auto start = std::chrono::steady_clock::now();
  keep_all();
  result_.iterations = 0;
  result_.excluded_trajectories.clear();
  solve_kept(warm_start);
  std::size_t kept = trajectories_.size();
  // Worst-met trajectory first, until the task is met or one trajectory is left. A QP failure
  // does not depend on the data (the constraints alone are infeasible): nothing to leave out.
  const std::size_t total = trajectories_.size();
  const auto may_leave_out_another = [&] {
    const double after = static_cast<double>(total - kept + 1);
    return kept > 1 && after <= settings_.max_excluded_fraction * static_cast<double>(total) + 1e-9;
  };
  while (settings_.exclude_trajectories && result_.status == StanceFitStatus::kRejectedAccuracy &&
         may_leave_out_another()) {
    const std::vector<double> errors = trajectory_errors();
    const auto worst =
        static_cast<std::size_t>(std::max_element(errors.begin(), errors.end()) - errors.begin());
    result_.excluded_trajectories.push_back(
        {trajectories_[worst].subject_id, errors[worst], result_.normalized_error_pct});
    leave_out(worst);
    --kept;
    solve_kept(true);
  }
  result_.trajectories_total = static_cast<int>(trajectories_.size());
  result_.trajectories_kept = static_cast<int>(kept);
  result_.solve_time_s = seconds_since(start);
  return result_;
}

void StanceFitCache::compute_metrics() {
  const int n = settings_.order + 1;
  const StanceStatistics& st = offset_stats_;
  Eigen::VectorXd c(kKinds * n);
  c << result_.coefficients.stiffness, result_.coefficients.equilibrium_torque,
      result_.coefficients.damping;
  const int ns = st.stance_points;
  const SumsQuality q = quality_from_sums(normal_, moment_, st.tau.head(ns).sum(),
                                          st.tau2.head(ns).sum(), sample_count_, c);
  result_.vaf = q.vaf();
  result_.sample_rmse_Nm_kg = std::sqrt(q.sse / sample_count_);
  // The model along the mean trajectories against the mean torque (it is linear in θ and θ̇, so
  // this is also the mean over strides of its predictions).
  const Eigen::ArrayXd cnt = st.count.head(ns).array();
  const Eigen::ArrayXd mean_ref = st.tau.head(ns).array() / cnt;
  const Eigen::ArrayXd mean_theta = st.theta.head(ns).array() / cnt;
  const Eigen::ArrayXd mean_theta_dot = st.theta_dot.head(ns).array() / cnt;
  const Eigen::ArrayXd k = (basis_ * result_.coefficients.stiffness).array();
  const Eigen::ArrayXd p = (basis_ * result_.coefficients.equilibrium_torque).array();
  const Eigen::ArrayXd b = (basis_ * result_.coefficients.damping).array();
  const Eigen::ArrayXd err = mean_ref - (-k * mean_theta + p - b * mean_theta_dot);
  result_.rmse_Nm_kg = std::sqrt(err.square().mean());
  const double ref_ss = (mean_ref - mean_ref.mean()).square().sum();
  result_.reference_vaf = ref_ss > 0.0 ? 1.0 - err.square().sum() / ref_ss : 0.0;
  result_.reference_peak_to_peak_Nm_kg = mean_ref.maxCoeff() - mean_ref.minCoeff();
  result_.normalized_error_pct =
      result_.reference_peak_to_peak_Nm_kg > 0.0
          ? 100.0 * result_.rmse_Nm_kg / result_.reference_peak_to_peak_Nm_kg
          : INFINITY;
  const double limit = settings_.acceptance_pct(joint_);
  if (result_.normalized_error_pct <= limit) {
    result_.status = StanceFitStatus::kAccepted;
    result_.reason.clear();
  } else {
    result_.status = StanceFitStatus::kRejectedAccuracy;
    result_.reason =
        fmt::format("normalized error {:.2f} % exceeds the {} acceptance threshold {:.1f} %",
                    result_.normalized_error_pct, to_string(joint_), limit);
  }
}

StanceConditioning StanceFitCache::conditioning() const {
  const int order = settings_.order;
  Eigen::MatrixXd mono(stats_.stance_points, order + 1);
  for (int k = 0; k < stats_.stance_points; ++k) {
    mono.row(k) = monomial_row(phase_at(static_cast<std::size_t>(k)) / stats_.toe_off_phase, order)
                      .transpose();
  }
  const Eigen::MatrixXd scaled = scaling_.asDiagonal() * normal_ * scaling_.asDiagonal();
  return {std::sqrt(condition_number(assemble_normal(stats_, mono))),
          std::sqrt(condition_number(normal_)), std::sqrt(condition_number(scaled))};
}

StanceFitResult fit_stance(const Dataset& data, const Task& task, Joint joint,
                           const StanceFitSettings& settings, const TrainingSelection& selection) {
  StanceFitCache cache(joint, stance_trajectories(data, task, joint, selection), settings,
                       selection.source == TrainingSource::kPopulationMean);
  return cache.solve(false);
}

}  // namespace legtune::fit
