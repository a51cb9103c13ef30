#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "legtune/control/device_settings.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/data/dataset.hpp"

// Offline assessment: run reference kinematics through a controller model and record what the
// prosthesis would command. The reference is open-loop: the recorded angles and
// velocities drive the model; nothing is simulated.

namespace legtune::assess {

/// What the assessment runs the model on: the leg's device settings and a user mass. The torque is
/// the controller's own law (control/joint_law.hpp) at that mass, reported per kg. The device
/// defaults to control::DeviceSettings{}' generic values; `legtune assess` and the interface pass
/// the Open-Source Leg's (io/builtin_device_settings.hpp), as `legtune export` does.
struct AssessSettings {
  control::DeviceSettings device;
  double user_mass_kg = 75.0;
};

/// One joint's reference trajectory at one task: angles and velocities, SI.
struct ReferenceJoint {
  data::Curve angle = data::Curve::Zero();
  data::Curve velocity = data::Curve::Zero();
};

struct ReferenceTask {
  Task task;
  std::array<ReferenceJoint, 2> joints;  ///< knee, ankle
  data::Curve thigh = data::Curve::Zero();  ///< global thigh angle (sit-stand phase)
  /// Mean stride (walking) or motion (sit-stand) duration: turns phase into time for the swing
  /// reference velocity and the controller's time-based blends.
  double stride_period_s = 1.1;
};

/// Reference kinematics per task: the population mean (subject = nullopt) or one subject's mean.
/// Velocities are the mean over strides of each stride's velocity (joint_velocity, data/dataset.hpp).
std::vector<ReferenceTask> reference_kinematics(const data::Dataset& data,
                                                std::optional<std::size_t> subject);

/// What a model commands along one reference, open loop: the recorded angles and velocities drive
/// the controller's law with the model's phase (stance before the model's toe-off, swing after).
/// The torque is the command of the leg's controller in steady walking (the second of two cycles):
/// stance impedance, swing tracking of θ_d with the device's swing gains, the blended stance ↔
/// swing transitions, the device limits. The stance impedance curves are the model's (unblended);
/// NaN in swing.
struct OpenLoopJoint {
  data::Curve torque;           ///< N·m/kg, whole cycle (the command divided by the user mass)
  data::Curve stiffness;        ///< N·m/(rad·kg), stance
  data::Curve damping;          ///< N·m·s/(rad·kg), stance
  data::Curve equilibrium;      ///< rad, stance
  data::Curve swing_reference;  ///< rad, the kinematic model θ_d over the whole cycle
};

struct OpenLoopTask {
  Task task;
  double toe_off_phase = 0.6;
  std::array<OpenLoopJoint, 2> joints;  ///< knee, ankle
};

struct OpenLoopRun {
  std::vector<OpenLoopTask> tasks;  ///< walking and sit-stand, in reference order
};

OpenLoopRun run_open_loop(const GaitModel& model, const std::vector<ReferenceTask>& reference,
                   const AssessSettings& settings = {});

}  // namespace legtune::assess
