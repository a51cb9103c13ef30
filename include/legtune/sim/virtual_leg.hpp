#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "legtune/control/controller_model.hpp"
#include "legtune/sim/leg_plant.hpp"
#include "legtune/sim/task_stride.hpp"

// The virtual leg: the device model (LegPlant) in MuJoCo at 1 kHz, the thigh driven kinematically
// along a task's stride, and the exported package running in the leg's own library
// (legtune_load_model / legtune_step) at 200 Hz, its sensor inputs taken from the simulated state.
// Between control ticks the joints apply the last commanded impedance, τ = −K(θ − θ_eq) − Bθ̇, as
// the Open-Source Leg's drives do, limited by the package's torque limit and the actuator's peak
// torque. Every bench starts a fresh controller and first walks it open loop through three
// strides of the recorded stride (its phase estimate adapts as on the leg), then closes the loop
// from the recorded state at the bench's start. docs/simulation.md.

namespace legtune::sim {

class LoadedLegLibrary;  // the leg's library with the package loaded (src/sim)

/// One row of a bench's trace, per control tick of the closed-loop part.
struct TraceRow {
  double time_s = 0.0;  ///< from the first heel strike of the warm-up
  double thigh_angle_deg = 0.0, knee_angle_deg = 0.0, ankle_angle_deg = 0.0;
  double knee_torque_Nm = 0.0, ankle_torque_Nm = 0.0;          ///< applied (after the limits)
  double toe_height_m = 0.0, heel_height_m = 0.0;              ///< above the ground plane
  double phase = 0.0;                                          ///< the controller's estimate
  int mode = 0;                                                ///< the knee's LEGTUNE_MODE_*
  double true_phase = 0.0;                                     ///< phase in the recorded stride
  double knee_reference_deg = 0.0, ankle_reference_deg = 0.0;  ///< swing: θ_d; stance: the data
  double load_N = 0.0;                                         ///< the controller's load input
  double knee_stiffness_Nm_per_rad = 0.0, knee_damping_Nms_per_rad = 0.0;  ///< commanded
};

/// What a bench flags (stable identifiers, in the JSON).
struct Flags {
  std::vector<std::string> list;
  void raise(const std::string& flag);
};

struct SwingResult {
  double knee_peak_flexion_deg = 0.0, knee_peak_flexion_reference_deg = 0.0;
  double knee_peak_timing_pct = 0.0, knee_peak_reference_timing_pct = 0.0;
  double knee_rmse_deg = 0.0, ankle_rmse_deg = 0.0;  ///< against θ_d at the recorded phase
  double knee_at_heel_strike_deg = 0.0, knee_reference_at_heel_strike_deg = 0.0;
  double min_toe_clearance_m = 0.0;
  int scuffs = 0;
  /// The knee's speed when it reaches its extension stop in swing; 0 if it never does.
  double knee_extension_impact_speed_rad_s = 0.0;
  double peak_knee_torque_Nm = 0.0, peak_ankle_torque_Nm = 0.0;
  double peak_knee_speed_rad_s = 0.0, peak_ankle_speed_rad_s = 0.0;
  Flags flags;
};

struct StanceResult {
  /// Peak knee flexion of the loading response (the first half of stance), and its yield: that
  /// peak minus the knee angle at heel strike.
  double knee_loading_flexion_deg = 0.0, knee_loading_flexion_reference_deg = 0.0;
  double knee_loading_flexion_plus20_deg = 0.0;  ///< with the load 20 % higher
  double knee_loading_yield_deg = 0.0, knee_loading_yield_reference_deg = 0.0;
  double knee_loading_yield_plus20_deg = 0.0;
  double knee_at_toe_off_deg = 0.0, knee_at_toe_off_reference_deg = 0.0;
  /// Late stance (second half): the ankle's largest plantarflexion (most negative angle).
  double ankle_late_stance_min_deg = 0.0, ankle_late_stance_min_reference_deg = 0.0;
  double peak_knee_torque_Nm = 0.0, peak_ankle_torque_Nm = 0.0;
  Flags flags;
};

class VirtualLeg {
 public:
  /// Reads and checks the package (package::read_controller_package) for its mass and swing
  /// reference; the controller itself is the leg's library loading the same directory.
  VirtualLeg(LegPlant plant, std::filesystem::path package);
  ~VirtualLeg();

  /// Toe-off to heel strike with ground contact (heel and toe), hip height from the stride or the
  /// documented normative trajectory. Appends the closed-loop ticks to `trace` if given.
  SwingResult swing(const TaskStride& stride, std::vector<TraceRow>* trace = nullptr) const;
  /// Heel strike to toe-off without ground contact; the ground's load applied as external joint
  /// torques (−mean joint moment × mass × load scale), the load input the mean vertical ground
  /// reaction × mass × g × load scale; run at load scale 1 and 1.2.
  StanceResult stance(const TaskStride& stride, std::vector<TraceRow>* trace = nullptr) const;
  /// The same on the leg's library with this package loaded (simulate() loads it once for all tasks
  /// and restarts the controller before each run).
  SwingResult swing(const TaskStride& stride, LoadedLegLibrary& leg,
                    std::vector<TraceRow>* trace) const;
  StanceResult stance(const TaskStride& stride, LoadedLegLibrary& leg,
                      std::vector<TraceRow>* trace) const;
  const std::filesystem::path& package() const { return package_; }

  const LegPlant& plant() const { return plant_; }
  const control::ControllerModel& package_model() const { return *model_; }

 private:
  LegPlant plant_;
  std::filesystem::path package_;
  std::unique_ptr<control::ControllerModel> model_;
};

/// The passive leg (no controller, thigh held still, contact off), released at rest from
/// `knee_rad`: knee angle and mechanical energy (kinetic + potential, MuJoCo's) every physics step.
struct PassiveSample {
  double time_s, knee_rad, knee_rad_s, ankle_rad, energy_J;
};
struct PassiveSettings {
  double thigh_rad = 0.0;  ///< held there (flexion +): with it flexed the shank hangs mid-range
  double knee_rad = 0.1;
  double duration_s = 10.0;
  bool joint_damping = true;  ///< false: the reflected motor damping off (energy is conserved)
  bool lock_ankle = true;     ///< the ankle held rigid (a compound pendulum)
};
std::vector<PassiveSample> passive_swing(const LegPlant& plant, const PassiveSettings& settings);

}  // namespace legtune::sim
