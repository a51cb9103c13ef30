#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "legtune/core/gait_model.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/fit/model_fit.hpp"
#include "legtune/tuning/parameters.hpp"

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
  double ms = 0.0;  ///< solve time when regenerated
  std::string_view name() const { return fit::piece_name(piece); }  ///< "knee swing", ...
};

struct Regeneration {
  std::vector<PieceUpdate> pieces;  ///< every piece the model holds, in kModelPieces order
  double total_ms = 0.0;  ///< applying the parameters, re-solving, assembling the model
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

  /// Validates the parameters (Error naming key, value and bound; or the find_unfitted message),
  /// then refits what changed.
  Regeneration apply(const ClinicalParameters& parameters);
  /// The first parameter that `parameters` change from the session's and that needs a model
  /// piece the data did not allow (a sit-stand parameter of a walking-only session): its key,
  /// value, the only value it may keep (its default, as lower = upper), and a message naming the
  /// missing activity, why it is missing and the fix. nullopt when every change can be fitted.
  std::optional<ParameterViolation> find_unfitted(const ClinicalParameters& parameters) const;

  const ClinicalParameters& parameters() const { return parameters_; }
  /// The current model (assembled by the last apply, or the baseline).
  const GaitModel& model() const { return model_; }
  fit::FitReport report() const { return fitter_.report(); }
  std::vector<CarriedContribution> carried_contributions() const;
  const fit::GaitModelFitter& fitter() const { return fitter_; }

 private:
  /// Sets the training inputs (reference torques, bounds, trajectories) one parameter drives.
  void set_training_inputs(ParameterId id, const ClinicalParameters& p);

  fit::GaitModelFitter fitter_;
  ClinicalParameters parameters_;
  GaitModel model_;
  std::size_t baseline_task_ = 0;
  data::Curve level_ankle_torque_ = data::Curve::Zero();  ///< τ_ref,χB over stance, 0 after toe-off
  double level_toe_off_ = 0.6;
  std::vector<data::Curve> knee_trajectories_;  ///< untuned knee training trajectories per task
  std::vector<double> knee_toe_off_;      ///< per task
  fit::StanceJointBounds base_knee_bounds_;  ///< untuned: what stance flexion resistance scales
};

}  // namespace legtune::tuning
