#pragma once
#include <array>
#include <vector>

#include "legtune/core/gait_model.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/fit/model_piece.hpp"
#include "legtune/fit/sit_stand_fit.hpp"
#include "legtune/fit/stance_fit.hpp"
#include "legtune/fit/swing_fit.hpp"
#include "legtune/fit/task_continuity.hpp"
#include "legtune/fit/training_set.hpp"

// The whole controller model from a dataset: stance fits per walking task and joint, the swing
// kinematic models, the sit-stand fits, and the task-continuous stance model. GaitModelFitter keeps
// every piece's cache (what a tuning session keeps): building it reads the data once; solve_all()
// and model() then touch only the caches. Clinical tuning changes one cache's inputs and re-solves it.

namespace legtune::fit {

struct ModelFitSettings {
  StanceFitSettings stance;
  SwingFitSettings swing;
  SitStandFitSettings sit_stand;
  TrainingSelection training;
};

struct StanceTaskReport {
  Joint joint = Joint::kKnee;
  Task task;
  StanceFitResult result;
  bool excluded() const { return !result.accepted(); }
};

/// An activity the data lack: which, and why, with what data would add it ("<who> has no walking
/// trials (activity walk); add walking trials (any speed and incline) to fit the walking model").
struct UnavailableActivity {
  ModelActivity activity;
  std::string reason;
  /// The one-line note the reports print: "<activity>: not available: <reason>".
  std::string note() const;
  bool operator==(const UnavailableActivity&) const = default;
};

struct FitReport {
  std::vector<StanceTaskReport> stance;  ///< walking tasks × (knee, ankle)
  /// Mean VAF over the accepted stance fits (over training samples, and of the reference).
  std::array<double, 2> stance_vaf{}, stance_reference_vaf{};
  std::array<SwingFitResult, 2> swing;
  std::array<SitStandFitResult, 2> sit_stand;
  std::array<std::vector<NodeSource>, 2> stance_nodes;
  SitStandPhaseMap sit_stand_phase;
  /// The activities fitted; an activity the data lack is not available, and `unavailable` says
  /// why and what data would make it so.
  ModelActivities activities;
  std::vector<UnavailableActivity> unavailable;
  double fit_ms = 0.0;  ///< solve_all() + model(): the caches were built before
};

class GaitModelFitter {
 public:
  /// Reads the data once and builds every cache. The walking model is fitted when the selected
  /// subjects have walking trials, the sit-stand model when they have both sit-stand directions;
  /// an activity the data lack is left out (activities(), unavailable()). Throws Error naming the
  /// data set and what would make it acceptable if it has neither, or lacks channels the fits need.
  GaitModelFitter(const data::Dataset& data, const ModelFitSettings& settings = {});
  const ModelActivities& activities() const { return activities_; }
  /// Whether the model holds this piece (its activity was fitted).
  bool has(ModelPiece piece) const { return activities_.holds(piece_activity(piece)); }
  /// The activities the data lack, each with why and what data would add it (empty when the model
  /// holds both).
  const std::vector<UnavailableActivity>& unavailable() const { return unavailable_; }
  /// `activity`'s entry of unavailable(), nullptr when the model holds it.
  const UnavailableActivity* why_unavailable(ModelActivity activity) const;

  const ModelFitSettings& settings() const { return settings_; }
  const std::vector<Task>& walking_tasks() const { return tasks_; }
  StanceFitCache& stance(std::size_t task, Joint joint);
  const StanceFitCache& stance(std::size_t task, Joint joint) const;
  /// Throw Error (with the note saying why) when the model has no walking / sit-stand.
  SwingFitCache& swing(Joint joint);
  SitStandFitCache& sit_stand(Joint joint);

  /// Sets the stance bounds of one joint at every task (e.g. a scaled heel-strike minimum
  /// stiffness); the next solve uses them. Throws Error if they are inconsistent.
  void set_stance_bounds(Joint joint, const StanceJointBounds& bounds);
  /// Solves every piece (warm-started from each piece's last active set if asked).
  void solve_all(bool warm_start = false);
  /// Re-solves exactly the pieces in `dirty` that the model holds, the others keep their results
  /// (a piece of an activity the data lack is skipped). Returns each piece's
  /// solve time in ms (0 for a piece not solved), indexed by ModelPiece.
  std::array<double, kModelPieces.size()> solve(PieceSet dirty, bool warm_start = true);
  /// The evaluation-form model from the latest results. Throws Error if a joint has no accepted
  /// stance fit or a sit-stand QP failed.
  GaitModel model() const;
  /// The report of the latest results (fit_ms of the last solve_all + model).
  FitReport report() const;
  /// The task-continuous stance model of one joint from the latest results, with its node sources.
  StanceContinuity stance_continuity(Joint joint) const;

 private:
  void build_walking(const data::Dataset& data);

  ModelFitSettings settings_;
  std::string source_;  ///< the data set's name, for messages
  std::vector<Task> tasks_;
  std::vector<StanceFitCache> stance_;  ///< task-major: task * 2 + joint index
  std::vector<SwingFitCache> swing_;
  std::vector<SitStandFitCache> sit_stand_;
  SitStandPhaseMap phase_map_;
  ModelActivities activities_;
  std::vector<UnavailableActivity> unavailable_;
  double fit_ms_ = 0.0;
};

/// One call: build, solve, assemble. `report` (optional) receives the report.
GaitModel fit_gait_model(const data::Dataset& data, const ModelFitSettings& settings = {},
                         FitReport* report = nullptr);

}  // namespace legtune::fit
