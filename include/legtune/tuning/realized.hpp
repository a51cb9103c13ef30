#pragma once
#include <array>
#include <optional>
#include <vector>

#include "legtune/core/gait_model.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/fit/training_set.hpp"

// What each clinical parameter realized: its clinical quantity measured on the model the leg will
// run (evaluated along each task's mean trajectory, every phase sample of the 150-point grid),
// tuned against baseline. Nothing here reads the request: a parameter's realized change is what
// the two models command, so the screen can say what the leg will get.

namespace legtune::tuning {

/// The mean trajectories the realized quantities are measured along: every walking task's and
/// each sit-stand direction's mean kinematics (fit::mean_kinematics: the mean over subjects of
/// each subject's stride mean, what the assessment replays).
struct RealizedReference {
  std::vector<fit::TaskKinematics> walking;
  std::array<std::optional<fit::TaskKinematics>, 2> sit_stand;  ///< sit-to-stand, stand-to-sit
};
RealizedReference realized_reference(const data::Dataset& data, const std::vector<Task>& walking,
                                     bool sit_stand, const fit::TrainingSelection& selection);

/// Stance fractions x = s / toe-off at which the knee's stance stiffness is reported: heel strike
/// and weight acceptance (loading response ends at ~17 % of stance, Perry's gait phases, 10 % of a
/// ~60 % stance; the loading-response knee-moment peak lies near 30 %).
inline constexpr std::array<double, 4> kStiffnessReportFractions = {0.0, 0.1, 0.2, 0.3};

/// Peak plantarflexion (most negative) ankle torque over stance, N·m/kg, of the model's ankle
/// along the task's mean trajectory.
double push_off_peak_Nm_kg(const StanceJointModel& ankle, const fit::TaskKinematics& task);
/// Knee stance stiffness (projected, as the leg runs it) at stance fraction x of the task.
double stance_stiffness_at(const StanceJointModel& knee, const Task& task, double x);
/// Peak knee swing flexion of the kinematic model (rad) over the task's swing phases.
double swing_peak_flexion_rad(const SwingJointModel& knee, const StanceJointModel& knee_stance,
                              const Task& task);
/// Peak knee extensor (most negative) sit-stand torque, N·m/kg, along the direction's mean
/// trajectory (phase from the mean thigh angle).
double sit_stand_peak_knee_torque_Nm_kg(const SitStandJointModel& knee, const SitStandPhaseMap& map,
                                        const fit::TaskKinematics& direction);

/// The largest |τ(θ̄, 0) − τ(θ̄, θ̄̇)| over stance of a task and joint, N·m/kg: how far the torque
/// the leg would command with the joint held still at the mean angle is from what it commands
/// along the mean motion (the damping term's share). Large values mean a spring and a damper that
/// cancel along the data and push hard on a joint that stops.
double static_torque_deviation_Nm_kg(const StanceJointModel& joint,
                                     const fit::TaskKinematics& task);

/// The stance torque response to a deviation from the mean trajectory, τ(θ̄ + δ, θ̄̇) − τ(θ̄, θ̄̇) =
/// −K(s)·δ, N·m/kg, at every stance phase sample of the task: what a stiffness change does, which
/// the torque along the mean trajectory cannot show (the fit keeps that on the data).
std::vector<double> deviation_response_Nm_kg(const StanceJointModel& joint,
                                             const fit::TaskKinematics& task, double deviation_rad);
/// The deviation the screen shows the stiffness parameter's response to (5°).
inline constexpr double kDeviationResponseDeg = 5.0;

/// One walking task's realized quantities, baseline and tuned.
struct WalkingRealized {
  Task task;
  double push_off_baseline_Nm_kg = 0.0, push_off_Nm_kg = 0.0;
  double push_off_change_pct = 0.0;  ///< 100·(tuned / baseline − 1) of the peak
  double swing_peak_baseline_deg = 0.0, swing_peak_deg = 0.0;
  double swing_change_deg = 0.0;
  /// Knee stiffness at kStiffnessReportFractions, baseline and tuned, N·m/(rad·kg), and change %.
  std::array<double, 4> stiffness_baseline{}, stiffness{}, stiffness_change_pct{};
};

struct SitStandRealized {
  double peak_baseline_Nm_kg = 0.0, peak_Nm_kg = 0.0;
  double change_pct = 0.0;
  /// How the change is made, along the direction's mean trajectory (every sample): the largest
  /// change of the knee's stiffness K and damping B relative to the baseline's largest value
  /// there, %; of the equilibrium θ_eq(s, θ̇) the leg commands, in degrees and relative to the
  /// baseline's largest |θ_eq| there, %; and of the torque relative to the baseline's peak |τ|, %.
  double stiffness_change_pct = 0.0, damping_change_pct = 0.0;
  double equilibrium_change_deg = 0.0, equilibrium_change_pct = 0.0;
  double torque_change_pct = 0.0;
};

/// A sit-stand direction's realized quantities of `tuned` against `baseline` (knee models) along
/// its mean trajectory.
SitStandRealized sit_stand_realized(const SitStandJointModel& baseline,
                                    const SitStandJointModel& tuned, const SitStandPhaseMap& map,
                                    const fit::TaskKinematics& direction);

struct RealizedChanges {
  std::vector<WalkingRealized> walking;  ///< one per walking task, in the reference's order
  std::size_t level_task = 0;            ///< index of the baseline task (1.0 m/s, 0°) in walking
  std::array<std::optional<SitStandRealized>, 2> sit_stand;  ///< sit-to-stand, stand-to-sit
  /// The knee's response to a kDeviationResponseDeg deviation at the level task, per stance phase
  /// sample (phase in % of the cycle), baseline and tuned.
  std::vector<double> deviation_phase_pct, deviation_baseline_Nm_kg, deviation_Nm_kg;
  const WalkingRealized* level() const { return walking.empty() ? nullptr : &walking[level_task]; }
};

/// Every realized quantity of `tuned` against `baseline` along the reference trajectories. The
/// two models must hold the activities the reference has.
RealizedChanges realized_changes(const GaitModel& baseline, const GaitModel& tuned,
                                 const RealizedReference& reference);

}  // namespace legtune::tuning
