#include "legtune/fit/model_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "legtune/core/error.hpp"

namespace legtune::fit {

using data::Channel;
using data::Dataset;
using data::moment_channel;

namespace {

std::size_t joint_slot(Joint joint) {
  return static_cast<std::size_t>(prosthesis_index(joint));
}

/// Who the training set draws from, for messages: "the data set X" or "subject AB03 of X".
std::string selected_who(const Dataset& data, const TrainingSelection& sel) {
  return sel.source == TrainingSource::kOneSubject
             ? "subject " + sel.subject_id + " of the data set " + data.source()
             : "the data set " + data.source();
}

/// Whether a selected subject has a trial at the task.
bool selected_have(const Dataset& data, const Task& task, const TrainingSelection& sel) {
  for (std::size_t s = 0; s < data.subjects().size(); ++s) {
    if (sel.source == TrainingSource::kOneSubject && data.subjects()[s].id != sel.subject_id)
      continue;
    if (data.find(s, task) != nullptr) return true;
  }
  return false;
}

/// The walking tasks the selected subjects have (a one-subject fit uses that subject's tasks).
std::vector<Task> selected_walking_tasks(const Dataset& data, const TrainingSelection& sel) {
  std::vector<Task> out;
  for (const Task& t : data.walking_tasks()) {
    if (selected_have(data, t, sel)) out.push_back(t);
  }
  return out;
}

/// "" when the selected subjects have both sit-stand directions, else which they lack.
std::string missing_sit_stand(const Dataset& data, const TrainingSelection& sel) {
  std::vector<std::string> missing;
  for (Activity a : {Activity::kSitToStand, Activity::kStandToSit}) {
    if (!selected_have(data, sit_stand_task(a), sel)) missing.emplace_back(to_string(a));
  }
  if (missing.empty()) return "";
  return selected_who(data, sel) + " has no " + fmt::format("{}", fmt::join(missing, " or ")) +
         " trials";
}

/// The channels a fit reads: the prosthesis joints' angles and moments; sit-stand also the thigh
/// angle, from which the leg estimates its progress through the motion.
std::vector<Channel> channels_needed(bool sit_stand) {
  std::vector<Channel> out;
  for (Joint joint : kProsthesisJoints) {
    out.push_back(data::angle_channel(joint));
    out.push_back(moment_channel(joint));
  }
  if (sit_stand) out.push_back(Channel::kThighAngle);
  return out;
}

/// Throws Error naming the data set, the first selected trial of an activity to be fitted that
/// lacks a channel its fit reads, and the fix.
void require_channels(const Dataset& data, const TrainingSelection& sel,
                      const ModelActivities& fitted) {
  for (const data::Trial& t : data.trials()) {
    const bool sit_stand = t.task.activity != Activity::kWalk;
    if (!(sit_stand ? fitted.sit_stand : fitted.walking)) continue;
    const std::string& who = data.subjects()[t.subject].id;
    if (sel.source == TrainingSource::kOneSubject && who != sel.subject_id) continue;
    for (Channel c : channels_needed(sit_stand)) {
      if (t.has(c)) continue;
      std::vector<std::string> names;
      for (Channel n : channels_needed(sit_stand)) names.emplace_back(to_string(n));
      throw Error("model fit: the data set " + data.source() + ": trial " + who + " " +
                  describe(t.task) + " has no " + std::string(to_string(c)) + " samples; every " +
                  (sit_stand ? "sit-stand" : "walking") + " trial needs " +
                  fmt::format("{}", fmt::join(names, ", ")) +
                  " (add the channel, or leave such trials out of the data set)");
    }
  }
}

}  // namespace

std::string UnavailableActivity::note() const {
  return std::string(activity_name(activity)) + ": not available: " + reason;
}

const UnavailableActivity* GaitModelFitter::why_unavailable(ModelActivity activity) const {
  for (const UnavailableActivity& u : unavailable_)
    if (u.activity == activity) return &u;
  return nullptr;
}

GaitModelFitter::GaitModelFitter(const Dataset& data, const ModelFitSettings& settings)
    : settings_(settings),
      source_(data.source()),
      tasks_(selected_walking_tasks(data, settings.training)) {
  const TrainingSelection& sel = settings.training;
  if (sel.source == TrainingSource::kOneSubject && !data.subject_index(sel.subject_id)) {
    throw Error("model fit: training subject_id = '" + sel.subject_id + "' is not in the data set " +
                data.source() + " (name one of its subjects, or train on pooled_strides)");
  }
  const std::string no_sit_stand = missing_sit_stand(data, sel);
  activities_.walking = !tasks_.empty();
  activities_.sit_stand = no_sit_stand.empty();
  if (!activities_.walking && !activities_.sit_stand) {
    throw Error("model fit: " + selected_who(data, sel) +
                " has no walking trials (activity walk), and " + no_sit_stand +
                ": a model needs walking trials (any speed and incline) or both sit-stand "
                "directions (sit_to_stand and stand_to_sit trials)");
  }
  if (!activities_.walking) {
    unavailable_.push_back({ModelActivity::kWalking,
                            selected_who(data, sel) +
                                " has no walking trials (activity walk); add walking trials (any "
                                "speed and incline) to fit the walking model"});
  }
  if (!activities_.sit_stand) {
    unavailable_.push_back({ModelActivity::kSitStand,
                            no_sit_stand +
                                "; add sit_to_stand and stand_to_sit trials to fit the sit-stand "
                                "model"});
  }
  require_channels(data, sel, activities_);
  if (activities_.walking) build_walking(data);
  if (activities_.sit_stand) {
    phase_map_ = sit_stand_phase_map(data, settings.training);
    for (SitStandFitCache& c :
         make_sit_stand_caches(data, phase_map_, settings.sit_stand, settings.training))
      sit_stand_.push_back(std::move(c));
  }
}

void GaitModelFitter::build_walking(const Dataset& data) {
  const ModelFitSettings& settings = settings_;
  // Every subject's trajectory of every task, read once from its stride blocks; the swing fit's
  // training trajectories are the same sums' mean angles (all 150 phase samples).
  const bool mean_of_subjects = settings.training.source == TrainingSource::kPopulationMean;
  std::array<std::vector<data::Curve>, 2> swing_trajectories;
  std::array<std::vector<double>, 2> swing_strides;
  // The constraint rows depend on the settings and the joint's bounds only: one per joint.
  std::array<std::shared_ptr<const StanceConstraintRows>, 2> rows;
  for (Joint joint : kProsthesisJoints)
    rows[joint_slot(joint)] =
        stance_constraint_rows(settings.stance, settings.stance.bounds[joint_slot(joint)]);
  stance_.reserve(tasks_.size() * 2);
  for (const Task& task : tasks_) {
    for (Joint joint : kProsthesisJoints) {
      const StanceFitCache& c =
          stance_.emplace_back(joint, stance_trajectories(data, task, joint, settings.training),
                               settings.stance, mean_of_subjects, rows[joint_slot(joint)]);
      const StanceStatistics& st = c.statistics();
      swing_trajectories[joint_slot(joint)].push_back(st.theta.cwiseQuotient(st.count));
      swing_strides[joint_slot(joint)].push_back(st.count[0]);
    }
  }
  for (Joint joint : kProsthesisJoints) {
    const std::size_t j = joint_slot(joint);
    swing_.emplace_back(joint, tasks_, std::move(swing_trajectories[j]),
                        std::move(swing_strides[j]), settings.swing);
  }
}

SwingFitCache& GaitModelFitter::swing(Joint joint) {
  if (!activities_.walking)
    throw Error("model fit: " + why_unavailable(ModelActivity::kWalking)->note());
  return swing_[joint_slot(joint)];
}

SitStandFitCache& GaitModelFitter::sit_stand(Joint joint) {
  if (!activities_.sit_stand)
    throw Error("model fit: " + why_unavailable(ModelActivity::kSitStand)->note());
  return sit_stand_[joint_slot(joint)];
}

StanceFitCache& GaitModelFitter::stance(std::size_t task, Joint joint) {
  return stance_.at(task * 2 + joint_slot(joint));
}
const StanceFitCache& GaitModelFitter::stance(std::size_t task, Joint joint) const {
  return stance_.at(task * 2 + joint_slot(joint));
}

void GaitModelFitter::set_stance_bounds(Joint joint, const StanceJointBounds& bounds) {
  const auto rows = stance_constraint_rows(settings_.stance, bounds);
  for (std::size_t t = 0; t < tasks_.size(); ++t) stance(t, joint).set_bounds(bounds, rows);
  settings_.stance.bounds[joint_slot(joint)] = bounds;
}

std::array<double, kModelPieces.size()> GaitModelFitter::solve(PieceSet dirty, bool warm_start) {
  std::array<double, kModelPieces.size()> ms{};
  auto solve_piece = [&](ModelPiece piece, Joint joint) {
    double s = 0.0;
    switch (piece) {
      case ModelPiece::kKneeStance:
      case ModelPiece::kAnkleStance:
        for (std::size_t t = 0; t < tasks_.size(); ++t) {
          s += stance(t, joint).solve(warm_start).solve_time_s;
        }
        break;
      case ModelPiece::kKneeSwing:
      case ModelPiece::kAnkleSwing:
        s = swing(joint).solve().solve_time_s;
        break;
      case ModelPiece::kKneeSitStand:
      case ModelPiece::kAnkleSitStand:
        s = sit_stand(joint).solve(warm_start).solve_time_s;
        break;
    }
    ms[static_cast<std::size_t>(piece)] = 1e3 * s;
  };
  for (ModelPiece piece : kModelPieces) {
    if (!dirty.contains(piece) || !has(piece)) continue;
    solve_piece(piece, piece_joint(piece));
  }
  return ms;
}

void GaitModelFitter::solve_all(bool warm_start) {
  const auto start = std::chrono::steady_clock::now();
  solve(PieceSet::all(), warm_start);
  (void)model();  // the continuity step is part of the fit
  fit_ms_ = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

StanceContinuity GaitModelFitter::stance_continuity(Joint joint) const {
  std::vector<StanceNodeFit> nodes;
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    const StanceFitCache& c = stance(t, joint);
    StanceNodeFit node{tasks_[t].speed_mps, tasks_[t].incline_deg, std::nullopt, c.toe_off_phase()};
    if (c.result().accepted()) node.coefficients = c.result().coefficients;
    nodes.push_back(std::move(node));
  }
  if (std::none_of(nodes.begin(), nodes.end(), [](const auto& n) { return n.coefficients; })) {
    throw Error("model fit: the data set " + source_ + ": no walking task's " +
                std::string(to_string(joint)) + " stance fit was accepted (the first, " +
                describe(tasks_.front()) + ": " + stance(0, joint).result().reason +
                "); the walking model needs at least one. Check the " +
                std::string(to_string(moment_channel(joint))) +
                " channel's units (N*m/kg) and sign convention (positive in the direction of the "
                "positive angle); the limit, " +
                format_number(settings_.stance.acceptance_pct(joint)) +
                " % of the torque's range, is the paper's acceptance threshold");
  }
  // The model stores one bound table per joint (the evaluator projects onto it); the bounds are
  // per joint, so every task's cache holds the same ones (a tuning session sets them per joint).
  const StanceConstraintTables tables =
      stance_constraint_tables(stance(0, joint).bounds(), settings_.stance.constraint_grid_points);
  return build_stance_model(joint, nodes, settings_.stance.order, tables);
}

GaitModel GaitModelFitter::model() const {
  GaitModel m;
  m.activities = activities_;
  for (Joint joint : kProsthesisJoints) {
    const std::size_t j = joint_slot(joint);
    if (activities_.walking) {
      m.stance[j] = stance_continuity(joint).model;
      m.swing[j] = swing_[j].result().model;
    }
    if (activities_.sit_stand) {
      if (!sit_stand_[j].result().solved()) {
        throw Error("model fit: the " + std::string(to_string(joint)) +
                    " sit-stand QP did not solve (" + sit_stand_[j].result().message + ")");
      }
      m.sit_stand[j] = sit_stand_[j].result().model;
    }
  }
  if (activities_.sit_stand) m.sit_stand_phase = phase_map_;
  return m;
}

FitReport GaitModelFitter::report() const {
  FitReport r;
  std::array<int, 2> accepted{};
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    for (Joint joint : kProsthesisJoints) {
      const StanceFitResult& res = stance(t, joint).result();
      r.stance.push_back({joint, tasks_[t], res});
      if (res.accepted()) {
        const std::size_t j = joint_slot(joint);
        r.stance_vaf[j] += res.vaf;
        r.stance_reference_vaf[j] += res.reference_vaf;
        ++accepted[j];
      }
    }
  }
  for (Joint joint : kProsthesisJoints) {
    const std::size_t j = joint_slot(joint);
    if (accepted[j] > 0) r.stance_vaf[j] /= accepted[j], r.stance_reference_vaf[j] /= accepted[j];
    if (activities_.walking) r.swing[j] = swing_[j].result();
    if (activities_.sit_stand) r.sit_stand[j] = sit_stand_[j].result();
    if (accepted[j] > 0) {
      r.stance_nodes[j] = stance_continuity(joint).nodes;
    }
  }
  r.sit_stand_phase = phase_map_;
  r.activities = activities_;
  r.unavailable = unavailable_;
  r.fit_ms = fit_ms_;
  return r;
}

GaitModel fit_gait_model(const Dataset& data, const ModelFitSettings& settings, FitReport* report) {
  GaitModelFitter fitter(data, settings);
  fitter.solve_all(false);
  if (report != nullptr) *report = fitter.report();
  return fitter.model();
}

}  // namespace legtune::fit
