#include "legtune/fit/sit_stand_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/fit/least_squares.hpp"

namespace legtune::fit {

using data::angle_channel;
using data::Channel;
using data::Curve;
using data::Dataset;
using data::joint_velocity;
using data::mean_of_strides;
using data::moment_channel;
using data::stride_velocity;
using data::StrideBlock;
using data::Trial;

namespace {

constexpr int kN = static_cast<int>(kPhasePoints);

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<const Trial*> trials_of(const Dataset& data, Activity a, const TrainingSelection& sel) {
  try {
    return selected_trials(data, sit_stand_task(a), sel);
  } catch (const Error&) {
    if (sel.source == TrainingSource::kOneSubject && !data.subject_index(sel.subject_id)) throw;
    throw Error("sit-stand fit: no selected subject has a " + describe(sit_stand_task(a)) +
                " trial");
  }
}

/// L with P̃_i(x) = Σ_p L_ip x^p: L_ip = (−1)^(i+p) C(i, p) C(i + p, p).
Eigen::MatrixXd legendre_monomials(int order) {
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(order + 1, order + 1);
  auto choose = [](int n, int k) {
    double c = 1.0;
    for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
    return c;
  };
  for (int i = 0; i <= order; ++i) {
    for (int p = 0; p <= i; ++p) l(i, p) = ((i + p) % 2 ? -1.0 : 1.0) * choose(i, p) * choose(i + p, p);
  }
  return l;
}

double f_of(double knee_velocity, const SitStandFitSettings& settings) {
  return std::clamp(knee_velocity / settings.saturation_velocity_rad_s, 0.0, 1.0);
}

/// What both joints' sums share at one repetition: the powers of its phase and f(θ̇_knee).
struct RepetitionPhase {
  SitStandSums::PhasePowers powers;
  Curve f;
};

RepetitionPhase repetition_phase(const Curve& s, const Curve& knee_velocity, int order,
                                 const SitStandFitSettings& settings) {
  RepetitionPhase out{SitStandSums::phase_powers(s, order), Curve()};
  for (int k = 0; k < kN; ++k) out.f[k] = f_of(knee_velocity[k], settings);
  return out;
}

using JointDirectionSums = std::array<std::array<SitStandSums, 2>, 2>;

/// Every repetition of one trial, straight from its blocks: phase and f once per repetition, each
/// joint's velocity once (the knee's also gives f).
void add_trial(const Trial& t, const SitStandPhaseMap& map, const SitStandFitSettings& settings,
               std::size_t direction, JointDirectionSums& sums) {
  const StrideBlock& thigh = t.channel(Channel::kThighAngle);
  Curve s, knee_velocity, ankle_velocity;
  for (Eigen::Index r = 0; r < thigh.cols(); ++r) {
    for (int k = 0; k < kN; ++k) s[k] = map.phase(thigh(k, r));
    stride_velocity(t, Channel::kKneeAngle, r, knee_velocity);
    stride_velocity(t, Channel::kAnkleAngle, r, ankle_velocity);
    const RepetitionPhase phase = repetition_phase(s, knee_velocity, settings.order, settings);
    for (Joint joint : kProsthesisJoints) {
      const auto j = static_cast<std::size_t>(prosthesis_index(joint));
      sums[j][direction].add_repetition(phase.powers, phase.f, t.channel(angle_channel(joint)).col(r),
                                        joint == Joint::kKnee ? knee_velocity : ankle_velocity,
                                        t.channel(moment_channel(joint)).col(r));
    }
  }
}

/// The mean over trials of each trial's mean repetition, as one repetition.
void add_mean_of_trials(const std::vector<const Trial*>& trials, const SitStandPhaseMap& map,
                        const SitStandFitSettings& settings, std::size_t direction,
                        JointDirectionSums& sums) {
  Curve thigh = Curve::Zero();
  std::array<Curve, 2> theta{Curve::Zero(), Curve::Zero()}, vel = theta, moment = theta;
  for (const Trial* t : trials) {
    thigh += mean_of_strides(t->channel(Channel::kThighAngle));
    for (Joint joint : kProsthesisJoints) {
      const auto j = static_cast<std::size_t>(prosthesis_index(joint));
      theta[j] += mean_of_strides(t->channel(angle_channel(joint)));
      vel[j] += mean_of_strides(joint_velocity(*t, angle_channel(joint)));
      moment[j] += mean_of_strides(t->channel(moment_channel(joint)));
    }
  }
  const double n = static_cast<double>(trials.size());
  Curve s;
  for (int k = 0; k < kN; ++k) s[k] = map.phase(thigh[k] / n);
  const RepetitionPhase phase = repetition_phase(s, vel[0] / n, settings.order, settings);
  for (std::size_t j = 0; j < 2; ++j)
    sums[j][direction].add_repetition(phase.powers, phase.f, theta[j] / n, vel[j] / n,
                                      moment[j] / n);
}

}  // namespace

SitStandJointBounds default_knee_sit_stand_bounds() {
  const StanceJointBounds range = default_knee_stance_bounds();
  return {0.35, 0.0, 0.5, range.equilibrium_min_rad, range.equilibrium_max_rad};
}

SitStandJointBounds default_ankle_sit_stand_bounds() {
  const StanceJointBounds range = default_ankle_stance_bounds();
  return {0.05, 0.0, 0.5, range.equilibrium_min_rad, range.equilibrium_max_rad};
}

SitStandTorqueScale blended_sit_stand_scale(double rise_pct, double sit_pct, double blend) {
  SitStandTorqueScale s;
  const double a = percent_to_scale(rise_pct), b = percent_to_scale(sit_pct), mid = 0.5 * (a + b);
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    const double t =
        phase_at(k) * static_cast<double>(kPhasePoints) / (kPhasePoints - 1.0);  // 0..1
    const double up = std::clamp((t - (1.0 - blend)) / blend, 0.0, 1.0);
    const double down = std::clamp(t / blend, 0.0, 1.0);
    s.sit_to_stand[static_cast<int>(k)] = (1.0 - up) * a + up * mid;
    s.stand_to_sit[static_cast<int>(k)] = (1.0 - down) * mid + down * b;
  }
  return s;
}

SitStandPhaseMap sit_stand_phase_map(const Dataset& data, const TrainingSelection& sel) {
  std::vector<double> seated, standing;
  const int last = static_cast<int>(kPhasePoints) - 1;
  for (const Trial* t : trials_of(data, Activity::kSitToStand, sel)) {
    const auto& th = t->channel(Channel::kThighAngle);
    for (Eigen::Index j = 0; j < th.cols(); ++j)
      seated.push_back(th(0, j)), standing.push_back(th(last, j));
  }
  for (const Trial* t : trials_of(data, Activity::kStandToSit, sel)) {
    const auto& th = t->channel(Channel::kThighAngle);
    for (Eigen::Index j = 0; j < th.cols(); ++j)
      standing.push_back(th(0, j)), seated.push_back(th(last, j));
  }
  SitStandPhaseMap m;
  m.thigh_seated_rad = median(seated);
  m.thigh_standing_rad = median(standing);
  if (!(std::abs(m.thigh_seated_rad - m.thigh_standing_rad) > deg_to_rad(10.0))) {
    throw Error("sit-stand phase map: the data set " + data.source() +
                ": the sit_to_stand and stand_to_sit trials' median seated thigh angle " +
                format_number(rad_to_deg(m.thigh_seated_rad)) + " deg and standing " +
                format_number(rad_to_deg(m.thigh_standing_rad)) +
                " deg are less than 10 deg apart; each motion must run from seated (thigh near "
                "horizontal, about 90 deg) to standing (near 0 deg) or back: check the "
                "thigh_angle column (global thigh angle, flexion positive)");
  }
  return m;
}

SitStandSums::SitStandSums(int order_, bool velocity_dependent_)
    : order(order_), velocity_dependent(velocity_dependent_) {
  const int b = blocks();
  pair_moments = Eigen::MatrixXd::Zero(b * (b + 1) / 2, 2 * order + 1);
  tau_moments = Eigen::MatrixXd::Zero(kN, b * (order + 1));
}

SitStandSums::PhasePowers SitStandSums::phase_powers(const Curve& s, int order) {
  PhasePowers pw(kN, 2 * order + 1);
  pw.col(0).setOnes();
  for (int p = 1; p < pw.cols(); ++p) pw.col(p) = pw.col(p - 1).cwiseProduct(s);
  return pw;
}

namespace {

/// The pair values g_a g_b (a ≤ b) sample by sample: column k holds the pairs at sample k, so that
/// two consecutive pairs are one SSE2 register (fixed capacity: no heap).
using PairSamples = Eigen::Matrix<double, Eigen::Dynamic, kN, Eigen::ColMajor, 10, kN>;
using Packet = Eigen::Array2d;

Packet load(const double* p) {
  return Eigen::Map<const Packet>(p);
}

/// Σ_k pairs(i.., k)·s_k^p for `Cols` columns from p and 2·`RowPackets` rows from i, added to
/// `out` — in the order Eigen 3.4's matrix product sums pairsᵀ·s^p (gebp kernel, SSE2 doubles:
/// rows in packets of two, four rows by four columns at a time, then the columns after
/// the last multiple of four one at a time, then the last two rows). Each entry is one running
/// sum over k, except (`Split`) the last two rows' entries in the first multiple-of-four columns:
/// even k in one sum, odd k in another over the first multiple of eight samples, the two added,
/// then the last samples in order. The same order gives the same sums to the last bit as the
/// product this replaces (without its copies of both operands), and the sit-stand normal matrix
/// (condition ~1e10) passes every last bit on to the fitted coefficients. (With one power, order
/// 0, Eigen takes a matrix-vector product, summed otherwise: there the sums differ in the last
/// bits from what it gave.)
template <int RowPackets, int Cols, bool Split>
void add_pair_block(const PairSamples& pairs, const SitStandSums::PhasePowers& pw, int i, int p,
                    Eigen::MatrixXd& out) {
  Packet c[RowPackets][Cols], d[RowPackets][Cols];
  for (auto& r : c)
    for (Packet& x : r) x.setZero();
  for (auto& r : d)
    for (Packet& x : r) x.setZero();
  const int rows = static_cast<int>(pairs.rows());
  auto step = [&](int k, Packet(&acc)[RowPackets][Cols]) {
    for (int q = 0; q < RowPackets; ++q) {
      const Packet a = load(pairs.data() + k * rows + i + 2 * q);
      for (int j = 0; j < Cols; ++j) acc[q][j] += a * pw(k, p + j);
    }
  };
  int k = 0;
  if constexpr (Split) {
    for (; k + 8 <= kN; k += 2) step(k, c), step(k + 1, d);
    for (int q = 0; q < RowPackets; ++q)
      for (int j = 0; j < Cols; ++j) c[q][j] += d[q][j];
  }
  for (; k < kN; ++k) step(k, c);
  for (int q = 0; q < RowPackets; ++q) {
    for (int j = 0; j < Cols; ++j) {
      out(i + 2 * q, p + j) += c[q][j][0];
      out(i + 2 * q + 1, p + j) += c[q][j][1];
    }
  }
}

/// out += pairsᵀ·pw (out: pairs × powers), summed as add_pair_block describes. The pair count is
/// 6 or 10, so the rows are some blocks of four and one last pair.
void add_pair_moments(const PairSamples& pairs, const SitStandSums::PhasePowers& pw,
                      Eigen::MatrixXd& out) {
  const int rows = static_cast<int>(pairs.rows()), cols = static_cast<int>(pw.cols());
  const int rows4 = rows / 4 * 4, cols4 = cols / 4 * 4;
  for (int i = 0; i < rows4; i += 4) {
    for (int p = 0; p < cols4; p += 4) add_pair_block<2, 4, false>(pairs, pw, i, p, out);
    for (int p = cols4; p < cols; ++p) add_pair_block<2, 1, false>(pairs, pw, i, p, out);
  }
  const int last = rows4;  // the last two rows
  for (int p = 0; p < cols4; p += 4) add_pair_block<1, 4, true>(pairs, pw, last, p, out);
  for (int p = cols4; p < cols; ++p) add_pair_block<1, 1, false>(pairs, pw, last, p, out);
}

/// A repetition's sums for a joint with `Blocks` blocks g = (−θ, 1, [f], −θ̇), two samples at a
/// time: the pair values g_a g_b (for the pair sums Σ g_a g_b s^p after the loop), and the τ sums,
/// Σ over repetitions of τ g_a s^p at each time sample (column a·(n + 1) + p of tau_moments)
/// with τ·g_a and s^p loaded once for all (a, p) — each still g_a·τ times s^p added to the
/// previous repetitions'.
template <int Blocks>
void add_regressor_sums(const SitStandSums::PhasePowers& pw, const Curve& f,
                        const Eigen::Ref<const Eigen::VectorXd>& theta,
                        const Eigen::Ref<const Eigen::VectorXd>& velocity,
                        const Eigen::Ref<const Eigen::VectorXd>& moment, SitStandSums& sums) {
  constexpr int kPairs = Blocks * (Blocks + 1) / 2;
  const int m = sums.order + 1;
  PairSamples pairs(kPairs, kN);
  for (int k = 0; k < kN; k += 2) {
    Packet g[Blocks];
    g[0] = -load(theta.data() + k), g[1].setOnes(), g[Blocks - 1] = -load(velocity.data() + k);
    if constexpr (Blocks == 4) g[2] = load(f.data() + k);
    double* column = pairs.data() + k * kPairs;  // samples k and k + 1
    for (int a = 0, row = 0; a < Blocks; ++a) {
      for (int c = a; c < Blocks; ++c, ++row) {
        const Packet v = g[a] * g[c];
        column[row] = v[0], column[kPairs + row] = v[1];
      }
    }
    const Packet tau = load(moment.data() + k);
    Packet tg[Blocks];
    for (int a = 0; a < Blocks; ++a) tg[a] = g[a] * tau;
    for (int p = 0; p < m; ++p) {
      const Packet s = load(&pw(k, p));
      for (int a = 0; a < Blocks; ++a)
        sums.tau_moments.col(a * m + p).segment<2>(k).array() += tg[a] * s;
    }
  }
  add_pair_moments(pairs, pw, sums.pair_moments);
}

}  // namespace

void SitStandSums::add_repetition(const PhasePowers& pw, const Curve& f,
                                  const Eigen::Ref<const Eigen::VectorXd>& theta,
                                  const Eigen::Ref<const Eigen::VectorXd>& velocity,
                                  const Eigen::Ref<const Eigen::VectorXd>& moment) {
  if (velocity_dependent)
    add_regressor_sums<4>(pw, f, theta, velocity, moment, *this);
  else
    add_regressor_sums<3>(pw, f, theta, velocity, moment, *this);
  tau1 += moment;
  tau2 += moment.cwiseProduct(moment);
  count.array() += 1.0;
}

void SitStandSums::add(const Eigen::ArrayXd& s, const Eigen::ArrayXd& f,
                       const Eigen::ArrayXd& theta, const Eigen::ArrayXd& velocity,
                       const Eigen::ArrayXd& moment) {
  for (Eigen::Index r = 0; r < s.size() / kN; ++r) {
    const auto seg = [r](const Eigen::ArrayXd& x) { return x.segment(r * kN, kN).matrix(); };
    add_repetition(phase_powers(seg(s), order), seg(f), seg(theta), seg(velocity), seg(moment));
  }
}

Eigen::MatrixXd SitStandSums::normal() const {
  const int b = blocks(), m = order + 1;
  const Eigen::MatrixXd l = legendre_monomials(order);
  Eigen::MatrixXd g(b * m, b * m), hankel(m, m);
  for (int a = 0, row = 0; a < b; ++a) {
    for (int c = a; c < b; ++c, ++row) {
      for (int p = 0; p < m; ++p) {
        for (int q = 0; q < m; ++q) hankel(p, q) = pair_moments(row, p + q);
      }
      g.block(a * m, c * m, m, m) = l * hankel * l.transpose();
      g.block(c * m, a * m, m, m) = g.block(a * m, c * m, m, m).transpose();
    }
  }
  return g;
}

Eigen::MatrixXd SitStandSums::tau_rows() const {
  const int b = blocks(), m = order + 1;
  const Eigen::MatrixXd l = legendre_monomials(order);
  Eigen::MatrixXd out(b * m, kN);
  for (int a = 0; a < b; ++a) {
    const Eigen::MatrixXd moments = tau_moments.middleCols(a * m, m).transpose();
    out.middleRows(a * m, m) = l * moments;
  }
  return out;
}

SitStandSums sit_stand_sums(Joint joint, const SitStandPhaseMap& map,
                            const SitStandDirectionData& x, const SitStandFitSettings& settings) {
  SitStandSums sums(settings.order, joint == Joint::kKnee);
  const Eigen::Index n = x.thigh.size();
  Eigen::ArrayXd s(n), f(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    s[i] = map.phase(x.thigh.data()[i]);
    f[i] = f_of(x.knee_velocity.data()[i], settings);
  }
  auto flat = [n](const StrideBlock& b) { return Eigen::Map<const Eigen::ArrayXd>(b.data(), n); };
  sums.add(s, f, flat(x.angle), flat(x.velocity), flat(x.moment));
  return sums;
}

std::array<std::array<SitStandSums, 2>, 2> sit_stand_sums(const Dataset& data,
                                                          const SitStandPhaseMap& map,
                                                          const SitStandFitSettings& settings,
                                                          const TrainingSelection& selection) {
  std::array<std::array<SitStandSums, 2>, 2> out;
  for (Joint joint : kProsthesisJoints) {
    for (auto& d : out[static_cast<std::size_t>(prosthesis_index(joint))])
      d = SitStandSums(settings.order, joint == Joint::kKnee);
  }
  const std::array<Activity, 2> directions = {Activity::kSitToStand, Activity::kStandToSit};
  for (std::size_t d = 0; d < 2; ++d) {
    const std::vector<const Trial*> trials = trials_of(data, directions[d], selection);
    if (selection.source == TrainingSource::kPopulationMean) {
      add_mean_of_trials(trials, map, settings, d, out);
    } else {
      for (const Trial* t : trials) add_trial(*t, map, settings, d, out);
    }
  }
  return out;
}

namespace {

void validate(const SitStandJointBounds& b) {
  const char* where = "sit-stand fit bounds";
  if (!(b.stiffness_min_Nm_per_rad_kg > 0.0)) {
    throw_out_of_bounds(where, "stiffness_min_Nm_per_rad_kg", b.stiffness_min_Nm_per_rad_kg, 1e-12,
                        INFINITY);
  }
  if (!(b.damping_min_Nms_per_rad_kg >= 0.0 &&
        b.damping_min_Nms_per_rad_kg <= b.damping_max_Nms_per_rad_kg)) {
    throw_out_of_bounds(where, "damping_min_Nms_per_rad_kg", b.damping_min_Nms_per_rad_kg, 0.0,
                        b.damping_max_Nms_per_rad_kg);
  }
  if (!(b.equilibrium_min_rad <= b.equilibrium_max_rad)) {
    throw_out_of_bounds(where, "equilibrium_min_rad", b.equilibrium_min_rad, -INFINITY,
                        b.equilibrium_max_rad);
  }
}

void validate(const SitStandFitSettings& settings) {
  for (const SitStandJointBounds& b : settings.bounds) validate(b);
  if (settings.constraint_grid_points < 2) {
    throw_out_of_bounds("sit-stand fit settings", "constraint_grid_points",
                        settings.constraint_grid_points, 2, INFINITY);
  }
  if (settings.order < 0 || settings.order > kMaxPolynomialOrder) {
    throw_out_of_bounds("sit-stand fit settings", "order", settings.order, 0, kMaxPolynomialOrder);
  }
  if (!(settings.saturation_velocity_rad_s > 0.0)) {
    throw_out_of_bounds("sit-stand fit settings", "saturation_velocity_rad_s",
                        settings.saturation_velocity_rad_s, 1e-9, INFINITY);
  }
}

}  // namespace

SitStandFitCache::SitStandFitCache(Joint joint, const SitStandPhaseMap& map,
                                   const SitStandDirectionData& rise,
                                   const SitStandDirectionData& sit,
                                   const SitStandFitSettings& settings)
    : SitStandFitCache(joint,
                       {sit_stand_sums(joint, map, rise, (validate(settings), settings)),
                        sit_stand_sums(joint, map, sit, settings)},
                       settings) {}

SitStandFitCache::SitStandFitCache(Joint joint, const std::array<SitStandSums, 2>& directions,
                                   const SitStandFitSettings& settings)
    : joint_(joint),
      settings_(settings),
      velocity_dependent_(joint == Joint::kKnee),
      solver_(settings.qp) {
  validate(settings);
  for (std::size_t d = 0; d < 2; ++d) {
    const SitStandSums& x = directions[d];
    if (x.order != settings.order || x.velocity_dependent != velocity_dependent_) {
      throw_unexpected("sit-stand fit", "sums", "of this joint and order",
                       "order " + std::to_string(x.order));
    }
    normal_[d] = x.normal();
    tau_rows_[d] = x.tau_rows();
    tau1_[d] = x.tau1, tau2_[d] = x.tau2, count_[d] = x.count;
  }
  const Eigen::MatrixXd g = normal_[0] + normal_[1];
  const double samples = count_[0].sum() + count_[1].sum();
  scaling_ = unit_column_scaling(g, samples);
  set_scaled_hessian(g, samples, scaling_, settings.tikhonov, problem_);
  const auto& b = settings.bounds[static_cast<std::size_t>(prosthesis_index(joint))];
  build_constraints(b, 0);

  SitStandJointModel& model = result_.model;
  model.joint = joint;
  model.order = settings.order;
  model.saturation_velocity_rad_s = settings.saturation_velocity_rad_s;
  model.velocity_direction = 1.0;
  model.velocity_dependent = velocity_dependent_;
  model.stiffness_min = b.stiffness_min_Nm_per_rad_kg;
  model.damping_min = b.damping_min_Nms_per_rad_kg;
  model.damping_max = b.damping_max_Nms_per_rad_kg;
  rebuild_linear();
}

namespace {

/// One constraint as a row over the coefficients (blocks K, P₁, [P₂], B) and its right-hand side
/// (row · c ≥ rhs), for a value map `phi` (φ(s)ᵀ at a grid point, or a Bernstein row of an
/// interval) that turns a block's Legendre coefficients into the constrained value.
void constraint_row(SitStandConstraint kind, const Eigen::RowVectorXd& phi, int blocks,
                    const SitStandJointBounds& b, Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row,
                    double& rhs) {
  const Eigen::Index n = phi.size();
  auto block = [&](int k) { return row.segment(k * n, n); };
  row.setZero();
  rhs = 0.0;
  switch (kind) {
    case SitStandConstraint::kStiffnessMin:
      block(0) = phi, rhs = b.stiffness_min_Nm_per_rad_kg;
      break;
    case SitStandConstraint::kDampingMin:
      block(blocks - 1) = phi, rhs = b.damping_min_Nms_per_rad_kg;
      break;
    case SitStandConstraint::kDampingMax:
      block(blocks - 1) = -phi, rhs = -b.damping_max_Nms_per_rad_kg;
      break;
    case SitStandConstraint::kSitEquilibriumMin:
      block(2) = phi;
      [[fallthrough]];
    case SitStandConstraint::kRiseEquilibriumMin:  // P − θ_min·K ≥ 0
      block(1) = phi, block(0) = -b.equilibrium_min_rad * phi;
      break;
    case SitStandConstraint::kSitEquilibriumMax:
      block(2) = -phi;
      [[fallthrough]];
    case SitStandConstraint::kRiseEquilibriumMax:  // θ_max·K − P ≥ 0
      block(1) = -phi, block(0) = b.equilibrium_max_rad * phi;
      break;
  }
}

}  // namespace

void SitStandFitCache::build_constraints(const SitStandJointBounds& b, int equalities) {
  const int m = settings_.constraint_grid_points, order = settings_.order, n = order + 1;
  const int blocks = velocity_dependent_ ? 4 : 3, nu = blocks * n, kinds = constraint_kinds();
  const int interior = std::max(0, order - 1), rows = kinds * (m + (m - 1) * interior);
  problem_.inequality_matrix.resize(rows, nu);
  problem_.inequality_rhs.resize(rows);
  problem_.equality_matrix.resize(0, nu);
  problem_.equality_rhs.resize(0);
  // The layout documented at SitStandConstraint: grid rows by kind, then the Bernstein rows.
  for (int kind = 0; kind < kinds; ++kind) {
    for (int i = 0; i < m; ++i) {
      const int r = kind * m + i;
      constraint_row(static_cast<SitStandConstraint>(kind),
                     legendre_row(static_cast<double>(i) / (m - 1), order).transpose(), blocks, b,
                     problem_.inequality_matrix.row(r), problem_.inequality_rhs[r]);
    }
  }
  // Between grid points: every interior Bernstein coefficient of each bounded quantity (K − K_min,
  // P − θ_min·K, ...) ≥ 0 on every interval; with the grid rows (the end coefficients) the bound
  // then holds on the whole interval. The bounds are constants, so their Bernstein coefficients are
  // the constants themselves and the same right-hand sides apply.
  const std::vector<Eigen::MatrixXd> intervals = grid_bernstein_rows(m, order);
  int r = kinds * m;
  for (int kind = 0; kind < kinds; ++kind) {
    for (const Eigen::MatrixXd& bern : intervals) {
      for (int j = 1; j < order; ++j, ++r) {
        constraint_row(static_cast<SitStandConstraint>(kind), bern.row(j), blocks, b,
                       problem_.inequality_matrix.row(r), problem_.inequality_rhs[r]);
      }
    }
  }
  problem_.inequality_matrix = problem_.inequality_matrix * scaling_.asDiagonal();
  solver_.reserve(nu, equalities, rows);
}

void SitStandFitCache::hold_impedance(const std::optional<SitStandJointModel>& impedance,
                                      double equilibrium_min_rad) {
  SitStandJointBounds b = settings_.bounds[static_cast<std::size_t>(prosthesis_index(joint_))];
  if (!impedance) {
    build_constraints(b, 0);  // the untuned problem, row for row
    return;
  }
  const int n = settings_.order + 1, blocks = velocity_dependent_ ? 4 : 3, nu = blocks * n;
  if (impedance->order != settings_.order ||
      impedance->stiffness.size() != static_cast<std::size_t>(n) ||
      impedance->damping.size() != static_cast<std::size_t>(n)) {
    throw_unexpected("sit-stand fit", "held impedance", "a model of order " + std::to_string(n - 1),
                     "order " + std::to_string(impedance->order));
  }
  // Only the equilibria's lower (extension) bound moves, and never above the joint's own.
  b.equilibrium_min_rad = std::min(b.equilibrium_min_rad, equilibrium_min_rad);
  build_constraints(b, 2 * n);
  // K block (0) and B block (last) equal to the held coefficients, in the scaled variables
  // (c = scaling ∘ x).
  problem_.equality_matrix = Eigen::MatrixXd::Zero(2 * n, nu);
  problem_.equality_rhs.resize(2 * n);
  for (int i = 0; i < n; ++i) {
    const int k = i, d = (blocks - 1) * n + i;
    problem_.equality_matrix(i, k) = scaling_[k];
    problem_.equality_rhs[i] = impedance->stiffness[static_cast<std::size_t>(i)];
    problem_.equality_matrix(n + i, d) = scaling_[d];
    problem_.equality_rhs[n + i] = impedance->damping[static_cast<std::size_t>(i)];
  }
}

void SitStandFitCache::rebuild_linear() {
  const int nu = static_cast<int>(normal_[0].rows());
  moment_total_ = Eigen::VectorXd::Zero(nu);
  for (std::size_t d = 0; d < 2; ++d) {
    const Curve& s = d == 0 ? scale_.sit_to_stand : scale_.stand_to_sit;
    moment_[d] = tau_rows_[d] * s;
    moment_total_ += moment_[d];
  }
  set_scaled_linear(moment_total_, count_[0].sum() + count_[1].sum(), scaling_, problem_);
}

void SitStandFitCache::set_torque_scale(const SitStandTorqueScale& scale) {
  if (!scale.sit_to_stand.allFinite() || !scale.stand_to_sit.allFinite()) {
    throw Error("sit-stand fit: the torque scale has NaN or Inf values");
  }
  scale_ = scale;
  rebuild_linear();
}

const SitStandFitResult& SitStandFitCache::solve(bool warm_start) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::VectorXd c =
      solve_scaled(solver_, problem_, scaling_, warm_start, result_.active_set, qp_result_);
  result_.qp_status = qp_result_.status;
  result_.iterations = qp_result_.iterations;
  result_.active_set = qp_result_.active_set;
  result_.message = std::string(qp_result_.message);
  SitStandJointModel& m = result_.model;
  const int n = settings_.order + 1, blocks = velocity_dependent_ ? 4 : 3;
  if (qp_result_.status == qp::QpStatus::kSolved) {
    auto take = [&](int block) {
      return std::vector<double>(c.data() + block * n, c.data() + (block + 1) * n);
    };
    m.stiffness = take(0);
    m.equilibrium_torque_1 = take(1);
    m.equilibrium_torque_2 =
        velocity_dependent_ ? take(2) : std::vector<double>(static_cast<std::size_t>(n), 0.0);
    m.damping = take(blocks - 1);
    double sse_all = 0.0, t1_all = 0.0, t2_all = 0.0, n_all = 0.0;
    for (std::size_t d = 0; d < 2; ++d) {
      const Curve& s = d == 0 ? scale_.sit_to_stand : scale_.stand_to_sit;
      const double t2 = (tau2_[d].array() * s.array().square()).sum();
      const double t1 = (tau1_[d].array() * s.array()).sum();
      const double cnt = count_[d].sum();
      const SumsQuality q = quality_from_sums(normal_[d], moment_[d], t1, t2, cnt, c);
      (d == 0 ? result_.vaf_sit_to_stand : result_.vaf_stand_to_sit) = q.vaf();
      sse_all += q.sse, t1_all += t1, t2_all += t2, n_all += cnt;
    }
    result_.vaf = SumsQuality{sse_all, t2_all - t1_all * t1_all / n_all}.vaf();
    result_.rmse_Nm_kg = std::sqrt(sse_all / n_all);
  }
  result_.solve_time_s = seconds_since(start);
  return result_;
}

SitStandFitCache make_sit_stand_cache(const Dataset& data, Joint joint, const SitStandPhaseMap& map,
                                      const SitStandFitSettings& settings,
                                      const TrainingSelection& selection) {
  return SitStandFitCache(
      joint, sit_stand_sums(data, map, settings, selection)[static_cast<std::size_t>(prosthesis_index(joint))],
      settings);
}

std::array<SitStandFitCache, 2> make_sit_stand_caches(const Dataset& data,
                                                      const SitStandPhaseMap& map,
                                                      const SitStandFitSettings& settings,
                                                      const TrainingSelection& selection) {
  const auto sums = sit_stand_sums(data, map, settings, selection);
  return {SitStandFitCache(Joint::kKnee, sums[0], settings),
          SitStandFitCache(Joint::kAnkle, sums[1], settings)};
}

}  // namespace legtune::fit
