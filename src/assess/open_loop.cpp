#include "legtune/assess/open_loop.hpp"

#include <cmath>

#include "legtune/fit/training_set.hpp"
#include "legtune/control/joint_law.hpp"

namespace legtune::assess {

using control::GaitState;
using control::joint_command;
using control::joint_view;
using control::JointCommand;
using control::JointLawState;
using control::JointMode;
using control::JointModelView;
using control::JointState;
using data::Curve;
using data::Dataset;

namespace {

constexpr int kN = static_cast<int>(kPhasePoints);

/// Mean over subjects (or one subject) of per-subject means, for angle and velocity.
ReferenceTask reference_at(const Dataset& data, const Task& task,
                           std::optional<std::size_t> subject) {
  fit::TrainingSelection selection;
  selection.source = subject ? fit::TrainingSource::kOneSubject : fit::TrainingSource::kPopulationMean;
  if (subject) selection.subject_id = data.subjects().at(*subject).id;
  const fit::TaskKinematics k = fit::mean_kinematics(data, task, selection);
  ReferenceTask ref;
  ref.task = task;
  for (std::size_t i = 0; i < ref.joints.size(); ++i) ref.joints[i] = {k.angle[i], k.velocity[i]};
  ref.thigh = k.thigh;
  ref.stride_period_s = k.stride_period_s;
  return ref;
}

void store_impedance(OpenLoopJoint& joint, int k, const ImpedanceParams& p) {
  joint.stiffness[k] = p.stiffness;
  joint.damping[k] = p.damping;
  joint.equilibrium[k] = p.equilibrium;
}

OpenLoopJoint empty_joint() {
  const double nan = std::nan("");
  return {Curve::Constant(nan), Curve::Constant(nan), Curve::Constant(nan), Curve::Constant(nan),
          Curve::Constant(nan)};
}

/// One joint through the controller's law along the reference cycle: two cycles, the second
/// recorded, so the heel strike blends from the end of swing as in steady walking.
Curve commanded_torque(const GaitModel& model, int joint, const ReferenceTask& ref, double toe_off,
                       const AssessSettings& settings) {
  const auto i = static_cast<std::size_t>(joint);
  const JointModelView view = joint_view(model, joint);
  const bool walking = ref.task.activity == Activity::kWalk;
  const double dt = ref.stride_period_s / kN;
  JointLawState law;
  law.mode = walking ? JointMode::kSwing : JointMode::kSitStand;  // settled: no ramp-in
  Curve torque = Curve::Zero();
  for (int cycle = 0; cycle < 2; ++cycle) {
    for (int k = 0; k < kN; ++k) {
      const double s = phase_at(static_cast<std::size_t>(k));
      const JointMode mode = !walking         ? JointMode::kSitStand
                             : s < toe_off    ? JointMode::kStance
                                              : JointMode::kSwing;
      const GaitState gait{walking ? s : model.sit_stand_phase.phase(ref.thigh[k]),
                           ref.task.speed_mps, ref.task.incline_deg, ref.stride_period_s};
      const JointState state{ref.joints[i].angle[k], ref.joints[i].velocity[k], true, true};
      std::uint32_t flags = 0;
      const JointCommand c = joint_command(view, settings.user_mass_kg, settings.device, joint,
                                           mode, gait, state, dt, law, flags);
      torque[k] = c.torque_Nm / settings.user_mass_kg;
    }
  }
  return torque;
}

OpenLoopTask open_loop_walking(const GaitModel& model, const ReferenceTask& ref,
                               const AssessSettings& settings) {
  OpenLoopTask out;
  out.task = ref.task;
  const double v = ref.task.speed_mps, g = ref.task.incline_deg;
  out.toe_off_phase = evaluate_toe_off(model.stance[0], v, g);
  for (Joint j : kProsthesisJoints) {
    const auto i = static_cast<std::size_t>(prosthesis_index(j));
    OpenLoopJoint r = empty_joint();
    for (int k = 0; k < kN; ++k) {
      const double s = phase_at(static_cast<std::size_t>(k));
      r.swing_reference[k] = evaluate_swing(model.swing[i], s, v, g);
      if (s < out.toe_off_phase) store_impedance(r, k, evaluate_stance(model.stance[i], s, v, g));
    }
    r.torque = commanded_torque(model, prosthesis_index(j), ref, out.toe_off_phase, settings);
    out.joints[i] = r;
  }
  return out;
}

OpenLoopTask open_loop_sit_stand(const GaitModel& model, const ReferenceTask& ref,
                                 const AssessSettings& settings) {
  OpenLoopTask out;
  out.task = ref.task;
  out.toe_off_phase = std::nan("");
  for (Joint j : kProsthesisJoints) {
    const auto i = static_cast<std::size_t>(prosthesis_index(j));
    OpenLoopJoint r = empty_joint();
    for (int k = 0; k < kN; ++k) {
      const double s = model.sit_stand_phase.phase(ref.thigh[k]);
      store_impedance(r, k, evaluate_sit_stand(model.sit_stand[i], s, ref.joints[i].velocity[k]));
    }
    r.torque = commanded_torque(model, prosthesis_index(j), ref, out.toe_off_phase, settings);
    out.joints[i] = r;
  }
  return out;
}

}  // namespace

std::vector<ReferenceTask> reference_kinematics(const Dataset& data,
                                                std::optional<std::size_t> subject) {
  std::vector<ReferenceTask> out;
  for (std::size_t ti = 0; ti < data.tasks().size(); ++ti) {
    const Task& task = data.tasks()[ti];
    const bool present = subject ? data.find(*subject, ti) != nullptr : true;
    if (present) out.push_back(reference_at(data, task, subject));
  }
  return out;
}

OpenLoopRun run_open_loop(const GaitModel& model, const std::vector<ReferenceTask>& reference,
                   const AssessSettings& settings) {
  OpenLoopRun out;
  for (const ReferenceTask& ref : reference) {
    out.tasks.push_back(ref.task.activity == Activity::kWalk
                            ? open_loop_walking(model, ref, settings)
                            : open_loop_sit_stand(model, ref, settings));
  }
  return out;
}

}  // namespace legtune::assess
