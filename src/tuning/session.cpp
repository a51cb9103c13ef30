#include "legtune/tuning/session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <utility>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/tuning/adjustments.hpp"

namespace legtune::tuning {

using data::Curve;
using data::Dataset;

namespace {

using Clock = std::chrono::steady_clock;

/// What the push-off calibration may apply to the level-ground reference (%): a request at the
/// slider's bounds needs ~1.3× of it; beyond these the bump would reverse or triple the torque.
constexpr double kPushOffAppliedMinPct = -90.0, kPushOffAppliedMaxPct = 150.0;
/// And to the knee's heel-strike stiffness floor (%): it stays above the stance minimum.
constexpr double kStanceFlexionAppliedMinPct = -85.0, kStanceFlexionAppliedMaxPct = 150.0;
/// A softer knee's floor stays at least this fraction below its ceiling over the window.
constexpr double kSofterFloorGap = 0.10;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// The mean reference torque of a stance fit's training set over stance (0 after toe-off).
Curve mean_stance_torque(const fit::StanceStatistics& stats) {
  Curve out = Curve::Zero();
  for (int k = 0; k < stats.stance_points; ++k) {
    if (stats.count[k] > 0) out[k] = stats.tau[k] / stats.count[k];
  }
  return out;
}

std::size_t find_baseline(const std::vector<Task>& tasks) {
  std::size_t best = 0;
  double best_distance = 1e18;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const double d = std::abs(tasks[t].speed_mps - kBaselineSpeedMps) * 100.0 +
                     std::abs(tasks[t].incline_deg - kBaselineInclineDeg);
    if (d < best_distance) best_distance = d, best = t;
  }
  return best;
}

}  // namespace

std::vector<std::string> Regeneration::regenerated() const {
  std::vector<std::string> out;
  for (const auto& p : pieces) {
    if (p.regenerated) out.emplace_back(p.name());
  }
  return out;
}

std::vector<std::string> Regeneration::reused() const {
  std::vector<std::string> out;
  for (const auto& p : pieces) {
    if (!p.regenerated) out.emplace_back(p.name());
  }
  return out;
}

TuningSession::TuningSession(const Dataset& data, const fit::ModelFitSettings& settings)
    : fitter_(data, settings) {
  const auto& tasks = fitter_.walking_tasks();
  if (fitter_.activities().walking) {
    baseline_task_ = find_baseline(tasks);
    const auto& level = fitter_.stance(baseline_task_, Joint::kAnkle);
    level_ankle_torque_ = mean_stance_torque(level.statistics());
    level_toe_off_ = level.toe_off_phase();
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      knee_trajectories_.push_back(fitter_.swing(Joint::kKnee).trajectory(t));
      knee_toe_off_.push_back(fitter_.stance(t, Joint::kKnee).toe_off_phase());
    }
  }
  base_knee_bounds_ = fitter_.settings().stance.bounds[prosthesis_index(Joint::kKnee)];
  fitter_.solve_all(false);
  model_ = fitter_.model();
  baseline_model_ = model_;
  reference_ =
      tuning::realized_reference(data, fitter_.activities().walking ? tasks : std::vector<Task>{},
                                 fitter_.activities().sit_stand, settings.training);
}

void TuningSession::set_push_off(double applied_pct) {
  push_off_applied_pct_ = applied_pct;
  const Curve psi = push_off_offset(level_ankle_torque_, level_toe_off_, applied_pct);
  for (std::size_t t = 0; t < fitter_.walking_tasks().size(); ++t) {
    fitter_.stance(t, Joint::kAnkle).set_torque_offset(psi);
  }
}

double TuningSession::level_push_off_realized_pct() {
  const StanceJointModel ankle = fitter_.stance_continuity(Joint::kAnkle).model;
  const fit::TaskKinematics& level = reference_.walking[baseline_task_];
  const double base = push_off_peak_Nm_kg(baseline_model_.stance[1], level);
  return base != 0.0 ? 100.0 * (push_off_peak_Nm_kg(ankle, level) / base - 1.0) : 0.0;
}

namespace {

/// Secant on the applied value until realize(applied) is within tolerance of the request (the
/// relations are close to linear: two or three solves). Every solve is cold, so the result depends
/// on the request only. Ends with the best applied value set and solved; returns it.
double calibrate(double requested, double realized_first, double lo, double hi,
                 const std::function<double(double)>& realize) {
  constexpr double kTolerance = 0.02;  // percentage points
  constexpr int kMaxSolves = 6;
  double applied_a = requested, realized_a = realized_first;
  double best_applied = applied_a, best_error = std::abs(realized_a - requested);
  if (requested == 0.0 || best_error <= kTolerance) return requested;
  double applied_b =
      std::abs(realized_a) > 1e-6 ? requested * requested / realized_a : 1.3 * requested;
  double last = applied_a;
  for (int solve = 0; solve < kMaxSolves; ++solve) {
    applied_b = std::clamp(applied_b, lo, hi);
    const double realized_b = realize(applied_b);
    last = applied_b;
    const double error = std::abs(realized_b - requested);
    if (error < best_error) best_error = error, best_applied = applied_b;
    if (error <= kTolerance || realized_b == realized_a || applied_b == applied_a) break;
    const double next =
        applied_b + (requested - realized_b) * (applied_b - applied_a) / (realized_b - realized_a);
    applied_a = applied_b, realized_a = realized_b, applied_b = next;
  }
  if (best_applied != last) realize(best_applied);
  return best_applied;
}

}  // namespace

void TuningSession::calibrate_push_off(double requested_pct) {
  // The pooled fit delivers most, not all, of a level-ground reference change at the model's peak,
  // nearly linearly: the applied percentage is calibrated so that the level peak realizes the
  // request (docs/fitting.md, "Realized push-off").
  bool iterated = false;
  calibrate(requested_pct, level_push_off_realized_pct(), kPushOffAppliedMinPct,
            kPushOffAppliedMaxPct, [&](double applied) {
              set_push_off(applied);
              solve_level_first(Joint::kAnkle);
              iterated = true;
              return level_push_off_realized_pct();
            });
  if (iterated) fitter_.solve({fit::ModelPiece::kAnkleStance}, false);
}

void TuningSession::solve_level_first(Joint joint) {
  // While calibrating, only the level task's fit is measured: the model at a grid node is that
  // node's own fit when it is accepted. A rejected level task is bridged from its neighbours,
  // which must then be solved for these inputs too (never stale from another parameter set).
  fit::StanceFitCache& level = fitter_.stance(baseline_task_, joint);
  if (!level.solve(false).accepted())
    fitter_.solve(
        {joint == Joint::kAnkle ? fit::ModelPiece::kAnkleStance : fit::ModelPiece::kKneeStance},
        false);
}

void TuningSession::set_stance_flexion_resistance(double applied_pct) {
  stance_flexion_applied_pct_ = applied_pct;
  fit::StanceJointBounds bounds = base_knee_bounds_;
  bounds.stiffness_min_heel_strike_Nm_per_rad_kg *= percent_to_scale(applied_pct);
  bounds.stiffness_min_heel_strike_Nm_per_rad_kg =
      std::max(bounds.stiffness_min_heel_strike_Nm_per_rad_kg, bounds.stiffness_min_Nm_per_rad_kg);
  bounds.stiffness_max_heel_strike_Nm_per_rad_kg = 0.0;
  if (applied_pct < 0.0) {
    // Softer: the level fit's K at heel strike sits above the floor, which a lower floor cannot
    // pull down. A ceiling over the window does: the untuned level K(0) scaled by the request.
    // The floor stays the untuned one until it would come within kSofterFloorGap of the ceiling
    // (equal over the window's flat part they would pin the polynomial K to a constant), so the
    // setting is continuous at 0.
    const double ceiling = std::max(
        level_heel_strike_stiffness(baseline_model_.stance[0]) * percent_to_scale(applied_pct),
        base_knee_bounds_.stiffness_min_Nm_per_rad_kg);
    bounds.stiffness_max_heel_strike_Nm_per_rad_kg = ceiling;
    bounds.stiffness_min_heel_strike_Nm_per_rad_kg =
        std::max(std::min(base_knee_bounds_.stiffness_min_heel_strike_Nm_per_rad_kg,
                          (1.0 - kSofterFloorGap) * ceiling),
                 base_knee_bounds_.stiffness_min_Nm_per_rad_kg);
  }
  fitter_.set_stance_bounds(Joint::kKnee, bounds);
}

double TuningSession::level_heel_strike_stiffness(const StanceJointModel& knee) const {
  return stance_stiffness_at(knee, reference_.walking[baseline_task_].task, 0.0);
}

double TuningSession::level_heel_strike_stiffness_realized_pct() {
  const double base = level_heel_strike_stiffness(baseline_model_.stance[0]);
  const double tuned = level_heel_strike_stiffness(fitter_.stance_continuity(Joint::kKnee).model);
  return base != 0.0 ? 100.0 * (tuned / base - 1.0) : 0.0;
}

void TuningSession::calibrate_stance_flexion_resistance(double requested_pct) {
  // The level fit's heel-strike stiffness sits a little above the untuned floor, so scaling the
  // floor by the request realizes less than it; the floor's scale (and, softer, the ceiling's) is
  // calibrated on the level task's K at heel strike.
  bool iterated = false;
  calibrate(requested_pct, level_heel_strike_stiffness_realized_pct(), kStanceFlexionAppliedMinPct,
            kStanceFlexionAppliedMaxPct, [&](double applied) {
              set_stance_flexion_resistance(applied);
              solve_level_first(Joint::kKnee);
              iterated = true;
              return level_heel_strike_stiffness_realized_pct();
            });
  if (iterated) fitter_.solve({fit::ModelPiece::kKneeStance}, false);
}

void TuningSession::set_training_inputs(ParameterId id, const ClinicalParameters& p) {
  switch (id) {
    case ParameterId::kPushOff:
      set_push_off(p.push_off_pct);
      return;
    case ParameterId::kStanceFlexionResistance:
      set_stance_flexion_resistance(p.stance_flexion_resistance_pct);
      return;
    case ParameterId::kSwingKneeFlexion: {
      auto& swing = fitter_.swing(Joint::kKnee);
      for (std::size_t t = 0; t < knee_trajectories_.size(); ++t) {
        swing.set_trajectory_offset(t, swing_flexion_offset(knee_trajectories_[t], knee_toe_off_[t],
                                                            p.swing_knee_flexion_deg));
      }
      return;
    }
    case ParameterId::kSitToStand:
    case ParameterId::kStandToSit: {
      // One scale curve from both (blended around standing): set from the pair either way.
      fit::SitStandFitCache& knee = fitter_.sit_stand(Joint::kKnee);
      knee.set_torque_scale(fit::blended_sit_stand_scale(p.sit_to_stand_pct, p.stand_to_sit_pct));
      // K(s) and B(s) are shared by both directions: held at the untuned fit while tuned, so a
      // change goes through the equilibria (e₁ rising, e₁ + e₂ sitting down) and a direction left
      // at 0 % keeps its impedance. All zero: the untuned fit itself.
      const bool tuned = p.sit_to_stand_pct != 0.0 || p.stand_to_sit_pct != 0.0;
      knee.hold_impedance(tuned ? std::optional(baseline_model_.sit_stand[0]) : std::nullopt,
                          fit::kTunedEquilibriumMinRad);
      return;
    }
  }
}

std::optional<Violation> TuningSession::find_unfitted(const ClinicalParameters& p) const {
  for (const ParameterInfo& info : kParameters) {
    const double value = value_of(p, info);
    if (value == value_of(parameters_, info)) continue;
    for (fit::ModelPiece piece : fit::kModelPieces) {
      if (!info.dirties.contains(piece) || fitter_.has(piece)) continue;
      // The fitter says why the activity is missing and what data would add it.
      const fit::UnavailableActivity* missing = fitter_.why_unavailable(fit::piece_activity(piece));
      const std::string why = missing ? missing->note() : "the data set lacks its trials";
      return Violation{std::string(info.key),
                       std::string(info.key) + " = " + format_number(value) + " " +
                           std::string(info.unit) + " changes the " +
                           std::string(fit::piece_name(piece)) +
                           " model, which this session does not have (" + why + "); leave it at " +
                           format_number(info.default_value) + " " + std::string(info.unit),
                       true,
                       value,
                       info.default_value,
                       info.default_value};
    }
  }
  return std::nullopt;
}

Regeneration TuningSession::apply(const ClinicalParameters& p) {
  validate(p, "tuning parameters");
  const auto start = Clock::now();
  fit::PieceSet dirty;
  if (auto unfitted = find_unfitted(p)) throw ViolationError("tuning parameters", std::move(*unfitted));
  for (const ParameterInfo& info : kParameters) {
    if (value_of(p, info) == value_of(parameters_, info)) continue;
    set_training_inputs(info.id, p);
    dirty |= info.dirties;
  }
  // Cold solves: a warm start from another parameter set's active set can end ~1e-15 away, and
  // one parameter set must give one model, byte for byte, whatever path led to it.
  const auto ms = fitter_.solve(dirty, false);
  if (fitter_.activities().walking) {
    if (dirty.contains(fit::ModelPiece::kAnkleStance)) calibrate_push_off(p.push_off_pct);
    if (dirty.contains(fit::ModelPiece::kKneeStance))
      calibrate_stance_flexion_resistance(p.stance_flexion_resistance_pct);
  }
  Regeneration regen;
  for (fit::ModelPiece piece : fit::kModelPieces) {
    if (!fitter_.has(piece)) continue;  // an activity the data lack is neither re-solved nor kept
    regen.pieces.push_back({piece, dirty.contains(piece), ms[static_cast<std::size_t>(piece)]});
  }
  parameters_ = p;
  model_ = fitter_.model();
  regen.total_ms = ms_since(start);
  return regen;
}

std::vector<CarriedContribution> TuningSession::carried_contributions() const {
  std::vector<CarriedContribution> out;
  const Curve psi_pot = push_off_offset(level_ankle_torque_, level_toe_off_, push_off_applied_pct_);
  const auto& tasks = fitter_.walking_tasks();
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    out.push_back({tasks[t], psi_pot,
                   swing_flexion_offset(knee_trajectories_[t], knee_toe_off_[t],
                                        parameters_.swing_knee_flexion_deg)});
  }
  return out;
}

}  // namespace legtune::tuning
