#pragma once
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "legtune/control/controller.hpp"
#include "legtune/data/dataset.hpp"

// Closed-loop replay: recorded walking trials fed through the real-time controller tick by tick at
// a realistic rate, the phase estimated from the thigh as on the leg. Each trial's 150-point
// strides are laid end to end in time (stride j lasts its recorded duration) and sampled every
// 1/rate s by linear interpolation; the load is the vertical GRF × the subject's mass × g. The
// inputs are expressed in the leg's edge units (degrees) exactly as the C ABI receives them, so a
// replay and a run of liblegtune_controller.so on the same trace give identical outputs.

namespace legtune::assess {

struct ReplaySettings {
  double rate_hz = 200.0;          ///< the Open-Source Leg's control loop rate
  std::size_t warmup_strides = 3;  ///< strides excluded from the metrics (phase adaptation)
  double gravity_mps2 = 9.81;
  double speed_mps_override = -1.0;  ///< < 0: the trial's task speed
};

/// One tick of a resampled trial, inputs in edge units (as the ABI's LegtuneInputs).
struct ReplayTick {
  double knee_angle_deg, ankle_angle_deg, knee_velocity_deg_s, ankle_velocity_deg_s;
  double thigh_angle_deg, thigh_velocity_deg_s, load_N, speed_mps, incline_deg, dt_s;
  double time_s;
  double true_phase;  ///< s within the recorded stride
  bool true_stance;   ///< s below the stride's toe-off
  std::size_t stride;
  double knee_moment_Nm_per_kg, ankle_moment_Nm_per_kg;  ///< the able-bodied reference
};

std::vector<ReplayTick> resample_trial(const data::Trial& trial, double subject_mass_kg,
                                       const ReplaySettings& settings = {});
/// The controller's SI inputs for a tick (deg → rad through core/units, as the ABI does).
control::ControllerInputs controller_inputs(const ReplayTick& tick);

struct ReplayTrace {
  std::vector<ReplayTick> ticks;
  std::vector<control::ControllerOutputs> outputs;
};
/// Resets the controller and runs one trial through it.
ReplayTrace run_trial(control::Controller& controller, const data::Trial& trial,
                      double subject_mass_kg, const ReplaySettings& settings = {});

struct TimingError {
  double mean_abs_ms = 0.0, max_abs_ms = 0.0;
  std::size_t events = 0;  ///< recorded events matched with a controller switch
  std::size_t missed = 0;  ///< recorded events with no controller switch within a quarter stride
};
struct TaskJointTorqueError {
  Task task;
  Joint joint;
  double rmse_Nm_per_kg = 0.0;
  double reference_rms_Nm_per_kg = 0.0;  ///< the size of the reference, to read the RMSE against
  std::size_t ticks = 0;
};
struct ReplayReport {
  double rate_hz = 0.0;
  std::size_t warmup_strides = 0, trials = 0, strides = 0, ticks = 0;
  double phase_rmse_pct = 0.0;  ///< over all scored ticks
  double worst_trial_phase_rmse_pct = 0.0;
  TimingError heel_strike, toe_off;          ///< swing→stance and stance→swing switches
  std::vector<TaskJointTorqueError> torque;  ///< per walking task and prosthesis joint
  std::size_t safety_events = 0;             ///< rising edges of the fault flags
  std::size_t fault_ticks = 0;               ///< ticks with any fault flag
};

/// Replays every walking trial of the dataset (or of one subject) through the controller.
ReplayReport replay_dataset(control::Controller& controller, const data::Dataset& data,
                            std::optional<std::size_t> subject,
                            const ReplaySettings& settings = {});

nlohmann::json to_json(const ReplayReport& report);

/// The trace as CSV: the ABI's input fields in order, then its output fields (edge units), one
/// line per tick, numbers with 17 significant digits (exact round trip).
std::string trace_csv(const ReplayTrace& trace);

}  // namespace legtune::assess
