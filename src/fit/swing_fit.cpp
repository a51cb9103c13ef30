#include "legtune/fit/swing_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/fit/stance_fit.hpp"

namespace legtune::fit {

using data::Curve;
using data::Dataset;

namespace {

double normalized(double x, double lo, double hi) {
  return hi > lo ? std::clamp((x - lo) / (hi - lo), 0.0, 1.0) : 0.0;
}

int distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return static_cast<int>(std::unique(v.begin(), v.end()) - v.begin());
}

/// Without a ridge term a Bernstein degree d along an axis needs d + 1 distinct values there: the
/// degree is lowered to what the data support (0: constant along that axis), and the note says so.
SwingJointSettings supported_degrees(Joint joint, const SwingJointSettings& requested,
                                     const std::vector<Task>& tasks, double ridge,
                                     std::string& note) {
  if (ridge > 0.0) return requested;
  std::vector<double> speeds, inclines;
  for (const Task& t : tasks) speeds.push_back(t.speed_mps), inclines.push_back(t.incline_deg);
  const int ns = distinct(speeds), ng = distinct(inclines);
  SwingJointSettings out{std::min(requested.speed_degree, ns - 1),
                         std::min(requested.incline_degree, ng - 1)};
  auto say = [&](const char* axis, int from, int to, int values, const char* unit) {
    if (from == to) return;
    if (!note.empty()) note += "; ";
    note += std::string(to_string(joint)) + " swing " + axis + " degree lowered from " +
            std::to_string(from) + " to " + std::to_string(to) + ": the data have " +
            std::to_string(values) + " distinct " + unit + (values == 1 ? "" : "s") +
            (to == 0 ? " (the model is constant along it)" : "");
  };
  say("speed", requested.speed_degree, out.speed_degree, ns, "speed");
  say("incline", requested.incline_degree, out.incline_degree, ng, "incline");
  return out;
}

}  // namespace

SwingFitCache::SwingFitCache(Joint joint, std::vector<Task> tasks, std::vector<Curve> trajectories,
                             std::vector<double> stride_counts, const SwingFitSettings& settings)
    : joint_(joint),
      degrees_(settings.joints[static_cast<std::size_t>(prosthesis_index(joint))]),
      settings_(settings),
      tasks_(std::move(tasks)),
      trajectories_(std::move(trajectories)) {
  const std::size_t nt = tasks_.size();
  if (trajectories_.size() != nt || stride_counts.size() != nt || nt == 0) {
    throw_unexpected("swing fit", "trajectories", std::to_string(nt) + " (one per task, > 0)",
                     std::to_string(trajectories_.size()));
  }
  for (int d : {degrees_.speed_degree, degrees_.incline_degree}) {
    if (d < 0 || d > kMaxBernsteinDegree) {
      throw_out_of_bounds("swing fit settings", "Bernstein degree", d, 0, kMaxBernsteinDegree);
    }
  }
  result_.requested_degrees = degrees_;
  degrees_ = supported_degrees(joint, degrees_, tasks_, settings.ridge, result_.degree_note);
  if (!(settings.ridge >= 0.0))
    throw_out_of_bounds("swing fit settings", "ridge", settings.ridge, 0, INFINITY);
  stride_counts_ =
      Eigen::Map<const Eigen::VectorXd>(stride_counts.data(), static_cast<Eigen::Index>(nt));
  offsets_.assign(nt, Curve::Zero());
  speed_min_ = speed_max_ = tasks_[0].speed_mps;
  incline_min_ = incline_max_ = tasks_[0].incline_deg;
  for (const Task& t : tasks_) {
    speed_min_ = std::min(speed_min_, t.speed_mps), speed_max_ = std::max(speed_max_, t.speed_mps);
    incline_min_ = std::min(incline_min_, t.incline_deg),
    incline_max_ = std::max(incline_max_, t.incline_deg);
  }
  // An axis with one value (one speed, or one incline) has degree 0 there: the model is constant
  // along it and the range only keeps the normalization defined, so it gets a nominal width of
  // ±0.5 (m/s, deg) around the value (the model file's validator wants a range of positive width).
  if (speed_max_ - speed_min_ < 1e-6)
    speed_min_ = std::max(0.0, speed_min_ - 0.5), speed_max_ = speed_max_ + 0.5;
  if (incline_max_ - incline_min_ < 1e-6)
    incline_min_ = std::max(-45.0, incline_min_ - 0.5), incline_max_ = std::min(45.0, incline_max_ + 0.5);
  const int q = (degrees_.speed_degree + 1) * (degrees_.incline_degree + 1);
  task_basis_.resize(static_cast<Eigen::Index>(nt), q);
  for (std::size_t t = 0; t < nt; ++t)
    task_basis_.row(static_cast<Eigen::Index>(t)) =
        task_basis(tasks_[t].speed_mps, tasks_[t].incline_deg);
  // Without ridge the tasks must determine every weight (rank of Β = q).
  if (settings.ridge == 0.0 &&
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(task_basis_).rank() < q) {
    throw Error("swing fit: " + std::string(to_string(joint)) + " Bernstein degrees (speed " +
                std::to_string(degrees_.speed_degree) + ", incline " +
                std::to_string(degrees_.incline_degree) + ") need a full grid of distinct speeds " +
                "and inclines; the " + std::to_string(nt) +
                " tasks given do not determine them (record the missing speed-incline " +
                "combinations, lower swing degrees or set a ridge term)");
  }
  const int np = static_cast<int>(kPhasePoints);
  phase_basis_.resize(np, kFourierFunctions);
  for (int k = 0; k < np; ++k) {
    double b[kFourierFunctions];
    fourier_basis(phase_at(static_cast<std::size_t>(k)), b);
    phase_basis_.row(k) = Eigen::Map<Eigen::RowVectorXd>(b, kFourierFunctions);
  }
  const Eigen::MatrixXd gram = phase_basis_.transpose() * phase_basis_;
  phase_gram_ = gram.diagonal();
  projector_ = gram.ldlt().solve(phase_basis_.transpose());
  fourier_.resize(kFourierFunctions, static_cast<Eigen::Index>(nt));
  for (std::size_t t = 0; t < nt; ++t)
    fourier_.col(static_cast<Eigen::Index>(t)) = projector_ * trajectories_[t];
  fourier_offset_ = Eigen::MatrixXd::Zero(kFourierFunctions, static_cast<Eigen::Index>(nt));
}

Eigen::RowVectorXd SwingFitCache::task_basis(double speed, double incline) const {
  const int nv = degrees_.speed_degree + 1, ng = degrees_.incline_degree + 1;
  double bv[kMaxBernsteinDegree + 1], bg[kMaxBernsteinDegree + 1];
  bernstein(normalized(speed, speed_min_, speed_max_), degrees_.speed_degree, bv);
  bernstein(normalized(incline, incline_min_, incline_max_), degrees_.incline_degree, bg);
  Eigen::RowVectorXd row(nv * ng);
  for (int a = 0; a < nv; ++a) {
    for (int b = 0; b < ng; ++b) row[a * ng + b] = bv[a] * bg[b];
  }
  return row;
}

void SwingFitCache::set_trajectory_offset(std::size_t task, const Curve& offset) {
  if (task >= tasks_.size())
    throw_out_of_bounds("swing fit", "task index", static_cast<double>(task), 0,
                        static_cast<double>(tasks_.size()) - 1);
  if (!offset.allFinite()) throw Error("swing fit: the trajectory offset has NaN or Inf values");
  offsets_[task] = offset;
  fourier_offset_.col(static_cast<Eigen::Index>(task)) = projector_ * offset;
}

void SwingFitCache::clear_offsets() {
  for (auto& o : offsets_) o.setZero();
  fourier_offset_.setZero();
}

Curve SwingFitCache::trajectory(std::size_t task) const {
  return trajectories_[task] + offsets_[task];
}

Eigen::MatrixXd SwingFitCache::solve_weights(const Eigen::VectorXd& omega) const {
  const Eigen::MatrixXd bw = task_basis_.transpose() * omega.asDiagonal();  // ΒᵀΩ
  const Eigen::MatrixXd gram = bw * task_basis_;                            // ΒᵀΩΒ
  const Eigen::MatrixXd c = fourier_ + fourier_offset_;
  const int q = static_cast<int>(task_basis_.cols());
  Eigen::MatrixXd w(kFourierFunctions, q);
  if (settings_.ridge == 0.0) {
    const Eigen::LDLT<Eigen::MatrixXd> f(gram);
    w = f.solve(bw * c.transpose()).transpose();
    return w;
  }
  // Ridge λ‖W‖² on the phase-sample SSE: row k solves (ΒᵀΩΒ + λ/d_k I) w_k = ΒᵀΩ C_kᵀ, d_k the
  // k-th diagonal of FᵀF (FᵀF is diagonal on the uniform 150-point grid).
  for (int k = 0; k < kFourierFunctions; ++k) {
    const Eigen::MatrixXd a =
        gram + (settings_.ridge / phase_gram_[k]) * Eigen::MatrixXd::Identity(q, q);
    w.row(k) = a.ldlt().solve(bw * c.row(k).transpose()).transpose();
  }
  return w;
}

const SwingFitResult& SwingFitCache::solve() {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Index nt = static_cast<Eigen::Index>(tasks_.size());
  const Eigen::VectorXd omega = settings_.weighting == SwingTaskWeighting::kStrides
                                    ? stride_counts_
                                    : Eigen::VectorXd::Ones(nt);
  const Eigen::MatrixXd w = solve_weights(omega);
  SwingJointModel& m = result_.model;
  m.joint = joint_;
  m.speed_degree = degrees_.speed_degree;
  m.incline_degree = degrees_.incline_degree;
  m.speed_min_mps = speed_min_, m.speed_max_mps = speed_max_;
  m.incline_min_deg = incline_min_, m.incline_max_deg = incline_max_;
  m.weights.resize(static_cast<std::size_t>(w.size()));
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      m.weights.data(), w.rows(), w.cols()) = w;

  // Fit quality over the training trajectories (weighted as in the fit).
  const Eigen::MatrixXd predicted = phase_basis_ * w * task_basis_.transpose();  // 150 × tasks
  double sse = 0.0, sum = 0.0, sum2 = 0.0, weight = 0.0;
  for (Eigen::Index t = 0; t < nt; ++t) {
    const Curve y = trajectory(static_cast<std::size_t>(t));
    sse += omega[t] * (y - predicted.col(t)).squaredNorm();
    sum += omega[t] * y.sum();
    sum2 += omega[t] * y.squaredNorm();
    weight += omega[t] * static_cast<double>(kPhasePoints);
  }
  result_.vaf = 1.0 - sse / (sum2 - sum * sum / weight);
  result_.rmse_rad = std::sqrt(sse / weight);

  // Leave one task out: refit without it, predict it.
  result_.loto_task_rmse_rad.assign(static_cast<std::size_t>(nt), 0.0);
  double loto2 = 0.0;
  result_.loto_max_rmse_rad = 0.0;
  for (Eigen::Index t = 0; t < nt && nt > 1; ++t) {
    Eigen::VectorXd held = omega;
    held[t] = 0.0;
    const Eigen::MatrixXd wt = solve_weights(held);
    const Curve p = phase_basis_ * (wt * task_basis_.row(t).transpose());
    const double r = std::sqrt((trajectory(static_cast<std::size_t>(t)) - p).squaredNorm() /
                               static_cast<double>(kPhasePoints));
    result_.loto_task_rmse_rad[static_cast<std::size_t>(t)] = r;
    loto2 += r * r;
    result_.loto_max_rmse_rad = std::max(result_.loto_max_rmse_rad, r);
  }
  result_.loto_rmse_rad = std::sqrt(loto2 / static_cast<double>(nt));
  if (nt < 2) {  // nothing to hold out: undefined, not a perfect 0
    result_.loto_rmse_rad = result_.loto_max_rmse_rad = std::numeric_limits<double>::quiet_NaN();
    result_.loto_task_rmse_rad.assign(static_cast<std::size_t>(nt), result_.loto_rmse_rad);
  }
  result_.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result_;
}

SwingFitCache make_swing_cache(const Dataset& data, Joint joint, const SwingFitSettings& settings,
                               const TrainingSelection& selection) {
  std::vector<Task> tasks = data.walking_tasks();
  if (tasks.empty()) throw Error("swing fit: the dataset has no walking tasks");
  std::vector<Curve> trajectories;
  std::vector<double> counts;
  for (const Task& t : tasks) {
    // The same training trajectory the model fitter takes from its stance sums.
    const StanceStatistics st =
        combine_trajectories(stance_trajectories(data, t, joint, selection), {},
                             selection.source == TrainingSource::kPopulationMean);
    trajectories.push_back(st.theta.cwiseQuotient(st.count));
    counts.push_back(st.count[0]);
  }
  return SwingFitCache(joint, std::move(tasks), std::move(trajectories), std::move(counts),
                       settings);
}

}  // namespace legtune::fit
