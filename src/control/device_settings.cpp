#include "legtune/control/device_settings.hpp"

namespace legtune::control {

JointLimits default_knee_limits() {
  return JointLimits{};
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
