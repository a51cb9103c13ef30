#pragma once
#include <mujoco/mujoco.h>

#include <vector>

#include "leg_library.hpp"
#include "legtune/sim/leg_plant.hpp"
#include "legtune/sim/task_stride.hpp"
#include "plant_layout.hpp"

// The closed loop of the virtual leg: MuJoCo steps, the prescribed thigh, the joints' impedance
// between control ticks, the leg's library at every tick. Private to src/sim; virtual_leg.cpp
// turns the samples into bench results.

namespace legtune::sim {

/// One physics step of a closed-loop run (after the step).
struct StepSample {
  double time_s, true_phase;
  double thigh_rad, knee_rad, knee_rad_s, ankle_rad, ankle_rad_s;
  double knee_torque_Nm, ankle_torque_Nm;  ///< applied by the drives
  bool knee_torque_saturated, ankle_torque_saturated;
  double toe_height_m, heel_height_m;
  double contact_N;  ///< vertical force of the ground on the foot
  bool tick;         ///< a control tick started this step
  LegtuneInputs inputs;
  LegtuneOutputs outputs;  ///< the last tick's
};

/// The hip's vertical path: z(s) and its derivatives in phase.
struct HipPath {
  const PeriodicCurve* recorded = nullptr;  ///< the stride's own, if given
  // Otherwise the normative shape anchored at both ends of the run (see hip_path()).
  double s0 = 0.0, s1 = 1.0, z0 = 0.0, z1 = 0.0, half_excursion = 0.0;
  void at(double s, double out[3]) const;
};

struct RunSpec {
  double stride_start_s = 0.0;  ///< the heel strike of the stride the run belongs to
  double t_start_s = 0.0, t_end_s = 0.0;
  double mass_kg = 75.0;
  double load_scale = 1.0;
  bool contact = true;            ///< ground contact (swing); else the load comes from the data
  bool external_torques = false;  ///< stance: −mean moment × mass × load scale on each joint
  double torque_limit_Nm[2] = {0.0, 0.0};  ///< min(package limit, actuator peak)
  HipPath hip;
};

class Engine {
 public:
  Engine(const LegPlant& plant, double incline_deg);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Poses the leg (angles, hip height; velocities zero) and returns the heights of toe and heel
  /// above the ground.
  void pose(double thigh, double knee, double ankle, double hip_z, double& toe, double& heel);
  /// The closed loop from the recorded state at spec.t_start_s to spec.t_end_s.
  std::vector<StepSample> run(LoadedLegLibrary& leg, const TaskStride& stride, const RunSpec& spec);
  /// The passive leg: thigh held at thigh_rad, no controller, no contact.
  std::vector<StepSample> passive(double thigh_rad, double knee_rad, double duration_s,
                                  bool damping, bool lock_ankle, std::vector<double>* energy);

  double ground_normal_z() const { return nz_; }
  double gravity() const { return -m_->opt.gravity[2]; }

 private:
  /// Clearance of a foot contact sphere above the ground plane.
  double height(int geom) const;
  double foot_contact_force() const;
  void set_state(const TaskStride& stride, double s, const HipPath& hip);
  void drive_thigh(const TaskStride& stride, double s, const HipPath& hip);
  void apply_drives(const LegtuneOutputs& out, const RunSpec& spec, double s,
                    const TaskStride& stride, StepSample& sample);
  mjModel* m_;
  mjData* d_;
  PlantLayout at_;
  double nx_ = 0.0, nz_ = 1.0;
};

/// Inputs from the recorded stride at phase s (open-loop warm-up; the stance bench's load).
LegtuneInputs recorded_inputs(const TaskStride& stride, double s, double mass_kg, double load_scale,
                              double gravity);

/// A fresh controller (legtune_reset) ticked open loop through the recorded stride from t = 0 to
/// t_end_s. On the way, at checkpoint_s (≤ t_end_s), its state is saved in the loaded
/// library (legtune_save_state); a later warm-up of the same stride and mass in it starts from
/// there instead (legtune_restore_state). The warm-up's inputs are the recording's, never the
/// run's, so that state is bit for bit the one a warm-up from t = 0 reaches.
void warm_up(LoadedLegLibrary& leg, const TaskStride& stride, double mass_kg, double gravity,
             double checkpoint_s, double t_end_s);

}  // namespace legtune::sim
