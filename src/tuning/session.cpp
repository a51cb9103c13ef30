#include "legtune/tuning/session.hpp"

#include <chrono>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/tuning/adjustments.hpp"

namespace legtune::tuning {

using data::Curve;
using data::Dataset;

namespace {

using Clock = std::chrono::steady_clock;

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
}

void TuningSession::set_training_inputs(ParameterId id, const ClinicalParameters& p) {
  switch (id) {
    case ParameterId::kPushOff: {
      const Curve psi = push_off_offset(level_ankle_torque_, level_toe_off_, p.push_off_pct);
      for (std::size_t t = 0; t < fitter_.walking_tasks().size(); ++t) {
        fitter_.stance(t, Joint::kAnkle).set_torque_offset(psi);
      }
      return;
    }
    case ParameterId::kStanceFlexionResistance: {
      fit::StanceJointBounds bounds = base_knee_bounds_;
      bounds.stiffness_min_heel_strike_Nm_per_rad_kg *=
          percent_to_scale(p.stance_flexion_resistance_pct);
      fitter_.set_stance_bounds(Joint::kKnee, bounds);
      return;
    }
    case ParameterId::kSwingKneeFlexion: {
      auto& swing = fitter_.swing(Joint::kKnee);
      for (std::size_t t = 0; t < knee_trajectories_.size(); ++t) {
        swing.set_trajectory_offset(t, swing_flexion_offset(knee_trajectories_[t], knee_toe_off_[t],
                                                            p.swing_knee_flexion_deg));
      }
      return;
    }
    case ParameterId::kSitToStand:
    case ParameterId::kStandToSit:
      // One scale curve from both (blended around standing): set from the pair either way.
      fitter_.sit_stand(Joint::kKnee)
          .set_torque_scale(fit::blended_sit_stand_scale(p.sit_to_stand_pct, p.stand_to_sit_pct));
      return;
  }
}

std::optional<ParameterViolation> TuningSession::find_unfitted(const ClinicalParameters& p) const {
  for (const ParameterInfo& info : kParameters) {
    const double value = value_of(p, info);
    if (value == value_of(parameters_, info)) continue;
    for (fit::ModelPiece piece : fit::kModelPieces) {
      if (!info.dirties.contains(piece) || fitter_.has(piece)) continue;
      // The fitter's note for the missing activity says why and what data would make it.
      std::string why = "the data set lacks its trials";
      for (const std::string& note : fitter_.notes()) {
        if ((note.rfind("sit-stand", 0) == 0) == fit::is_sit_stand_piece(piece)) why = note;
      }
      return ParameterViolation{
          info.key, value, info.default_value, info.default_value,
          std::string(info.key) + " = " + format_number(value) + " " + std::string(info.unit) +
              " changes the " + std::string(fit::piece_name(piece)) +
              " model, which this session does not have (" + why + "); leave it at " +
              format_number(info.default_value) + " " + std::string(info.unit)};
    }
  }
  return std::nullopt;
}

Regeneration TuningSession::apply(const ClinicalParameters& p) {
  validate(p, "tuning parameters");
  const auto start = Clock::now();
  fit::PieceSet dirty;
  if (const auto unfitted = find_unfitted(p)) throw Error("tuning parameters: " + unfitted->message);
  for (const ParameterInfo& info : kParameters) {
    if (value_of(p, info) == value_of(parameters_, info)) continue;
    set_training_inputs(info.id, p);
    dirty |= info.dirties;
  }
  const auto ms = fitter_.solve(dirty, true);
  Regeneration regen;
  for (fit::ModelPiece piece : fit::kModelPieces) {
    if (!fitter_.has(piece)) continue;  // an activity the data lack is neither re-solved nor kept
    regen.pieces.push_back(
        {piece, dirty.contains(piece), ms[static_cast<std::size_t>(piece)]});
  }
  parameters_ = p;
  model_ = fitter_.model();
  regen.total_ms = ms_since(start);
  return regen;
}

std::vector<CarriedContribution> TuningSession::carried_contributions() const {
  std::vector<CarriedContribution> out;
  const Curve psi_pot = push_off_offset(level_ankle_torque_, level_toe_off_, parameters_.push_off_pct);
  const auto& tasks = fitter_.walking_tasks();
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    out.push_back({tasks[t], psi_pot,
                   swing_flexion_offset(knee_trajectories_[t], knee_toe_off_[t],
                                        parameters_.swing_knee_flexion_deg)});
  }
  return out;
}

}  // namespace legtune::tuning
