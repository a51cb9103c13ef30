#include "legtune/control/device_settings.hpp"

namespace legtune::control {

JointLimits default_knee_limits() {
  JointLimits k;
  // Swing damping chosen with the virtual leg (docs/simulation.md): on the Open-Source Leg's knee
  // (≈ 0.51 kg·m² with the reflected rotor) 3 N·m·s/rad (damping ratio ≈ 0.19) overshoots the
  // swing reference by 4–9° and strikes the extension stop at up to 10 rad/s; 25 (ratio ≈ 1.4)
  // tracks the peak within 4.4° at all 15 trained tasks and reaches full extension, if at all,
  // at under 1 rad/s.
  k.swing_damping_Nms_per_rad = 25.0;
  return k;
}

JointLimits default_ankle_limits() {
  JointLimits a;
  a.torque_limit_Nm = 180.0;  // push-off ~1.6 N·m/kg, higher on inclines
  a.angle_min_rad = deg_to_rad(-45.0);  // plantarflexion
  a.angle_max_rad = deg_to_rad(35.0);   // dorsiflexion
  a.swing_stiffness_Nm_per_rad = 200.0;
  a.swing_damping_Nms_per_rad = 2.0;
  return a;
}

}  // namespace legtune::control
