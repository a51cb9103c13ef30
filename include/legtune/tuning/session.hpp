#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "legtune/core/gait_model.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/fit/model_fit.hpp"
#include "legtune/tuning/parameters.hpp"
#include "legtune/tuning/realized.hpp"

// A tuning session: the fitted pieces of one controller model kept between parameter changes
// ("Generate model" in the paper's interface). Applying new clinical parameters sets the training
// inputs of the parameters that changed and re-solves exactly the pieces their rows in
// kParameters name (`dirties`), each warm-started from its last active set. The level-ground
// change (ψ_Pot, ψ_Flx) is carried to every slope and speed automatically.

namespace legtune::tuning {

/// One fitted piece and what happened to it in a regeneration.
struct PieceUpdate {
  fit::ModelPiece piece = fit::ModelPiece::kKneeStance;
  bool regenerated = false;
  double ms = 0.0;                                                  ///< solve time when regenerated
  std::string_view name() const { return fit::piece_name(piece); }  ///< "knee swing", ...
};

struct Regeneration {
  std::vector<PieceUpdate> pieces;  ///< every piece the model holds, in kModelPieces order
  double total_ms = 0.0;            ///< applying the parameters, re-solving, assembling the model
  std::vector<std::string> regenerated() const;  ///< names of the re-solved pieces
  std::vector<std::string> reused() const;       ///< names of the pieces kept as they were
};

/// What the session carried from level ground to one walking task.
struct CarriedContribution {
  Task task;
  data::Curve push_off_offset_Nm_kg;     ///< ψ_Pot: identical for every task by construction
  data::Curve swing_flexion_offset_rad;  ///< ψ_Flx: centred on this task's own peak swing flexion
};

class TuningSession {
 public:
  /// Builds every fit cache from the data and fits the untuned (baseline) model.
  explicit TuningSession(const data::Dataset& data, const fit::ModelFitSettings& settings = {});

  /// Validates the parameters (a ViolationError: validate()'s, or find_unfitted's as "tuning
  /// parameters: <message>"), then refits what changed. Its Violation is the caller's to map
  /// (the tuning service: a 422 naming the field), no second check needed.
  Regeneration apply(const ClinicalParameters& parameters);
  /// The first parameter that `parameters` change from the session's and that needs a model
  /// piece the data did not allow (a sit-stand parameter of a walking-only session): its key,
  /// value, the only value it may keep (its default, as lower = upper), and a message naming the
  /// missing activity, why it is missing and the fix. nullopt when every change can be fitted.
  std::optional<Violation> find_unfitted(const ClinicalParameters& parameters) const;

  const ClinicalParameters& parameters() const { return parameters_; }
  /// The current model (assembled by the last apply, or the baseline).
  const GaitModel& model() const { return model_; }
  fit::FitReport report() const { return fitter_.report(); }
  std::vector<CarriedContribution> carried_contributions() const;
  const fit::GaitModelFitter& fitter() const { return fitter_; }
  /// The untuned model fitted when the session was built.
  const GaitModel& baseline_model() const { return baseline_model_; }
  /// The mean trajectories realized quantities are measured along (tuning/realized.hpp).
  const RealizedReference& realized_reference() const { return reference_; }
  /// What the current model realizes against the baseline, parameter by parameter.
  RealizedChanges realized() const { return realized_changes(baseline_model_, model_, reference_); }
  /// The push-off percentage applied to the level-ground reference so that the model's level
  /// peak realizes the requested one (docs/fitting.md, "Realized push-off").
  double push_off_applied_pct() const { return push_off_applied_pct_; }
  /// Likewise the scale applied to the knee's heel-strike stiffness floor (%), calibrated so that
  /// the level task's heel-strike stiffness realizes the request where a floor can.
  double stance_flexion_applied_pct() const { return stance_flexion_applied_pct_; }

 private:
  /// Sets the training inputs (reference torques, bounds, trajectories) one parameter drives.
  void set_training_inputs(ParameterId id, const ClinicalParameters& p);
  /// Sets ψ_Pot for an applied level-ground percentage at every task.
  void set_push_off(double applied_pct);
  /// Re-solves the ankle stance with the applied push-off calibrated to realize the request.
  void calibrate_push_off(double requested_pct);
  double level_push_off_realized_pct();
  void set_stance_flexion_resistance(double applied_pct);
  void calibrate_stance_flexion_resistance(double requested_pct);
  /// K at heel strike of `knee` at the level task.
  double level_heel_strike_stiffness(const StanceJointModel& knee) const;
  double level_heel_strike_stiffness_realized_pct();
  /// Solves the level task's stance fit of a joint, and the joint's other tasks only if it is
  /// rejected (calibration steps; the whole piece is solved once afterwards).
  void solve_level_first(Joint joint);

  fit::GaitModelFitter fitter_;
  ClinicalParameters parameters_;
  GaitModel model_;
  GaitModel baseline_model_;
  RealizedReference reference_;
  double push_off_applied_pct_ = 0.0;
  double stance_flexion_applied_pct_ = 0.0;
  std::size_t baseline_task_ = 0;
  data::Curve level_ankle_torque_ = data::Curve::Zero();  ///< τ_ref,χB over stance, 0 after toe-off
  double level_toe_off_ = 0.6;
  std::vector<data::Curve> knee_trajectories_;  ///< untuned knee training trajectories per task
  std::vector<double> knee_toe_off_;            ///< per task
  fit::StanceJointBounds base_knee_bounds_;     ///< untuned: what stance flexion resistance scales
};

}  // namespace legtune::tuning
