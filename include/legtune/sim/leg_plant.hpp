#pragma once
#include <array>
#include <filesystem>
#include <memory>
#include <string>

// The physical leg the virtual leg simulates: a MuJoCo model (MJCF) of the prosthesis with the
// user's thigh above it, loaded from a documented device file (devices/open_source_leg.xml, built
// into the program; another file can be given). The transmission figures of the file's <custom>
// section are reflected through the transmission here, once: joint armature = rotor inertia ×
// ratio², joint damping = motor damping × ratio² (the swing is wrong by several degrees without
// them). MuJoCo types stay inside src/sim: the header hands out an opaque model.

struct mjModel_;

namespace legtune::sim {

/// What one actuated joint's drive is, from the device file.
struct JointDrive {
  double transmission_ratio = 0.0;
  double rotor_inertia_kgm2 = 0.0;
  double motor_damping_Nms_per_rad = 0.0;
  double peak_torque_Nm = 0.0;
  double peak_speed_rad_s = 0.0;
  /// Reflected through the transmission: what the joint sees.
  double armature_kgm2() const {
    return rotor_inertia_kgm2 * transmission_ratio * transmission_ratio;
  }
  double damping_Nms_per_rad() const {
    return motor_damping_Nms_per_rad * transmission_ratio * transmission_ratio;
  }
};

/// The device figures a report shows (the file's numbers, SI).
struct DeviceFigures {
  std::string name;                 ///< the MJCF model name
  std::array<JointDrive, 2> drive;  ///< knee, ankle
  double hip_height_excursion_m = 0.0;
  double thigh_length_m = 0.0;
  double knee_to_ankle_m = 0.0;
  double shank_foot_mass_kg = 0.0;                            ///< everything below the knee axis
  std::array<double, 2> knee_range_rad{}, ankle_range_rad{};  ///< the joint stops
  /// Moment of inertia of everything below the knee about the knee axis, ankle at 0, with and
  /// without the reflected armature (what a swing gain is chosen against).
  double knee_link_inertia_kgm2 = 0.0;
};

class LegPlant {
 public:
  /// Loads the built-in Open-Source Leg model (devices/open_source_leg.xml).
  static LegPlant open_source_leg();
  /// Loads an MJCF device file with the same bodies, joints, sites and <custom> numbers. Throws
  /// legtune::Error naming the file and what is missing or out of range.
  static LegPlant from_file(const std::filesystem::path& path);
  /// From MJCF text (`origin` names it in messages).
  static LegPlant from_mjcf(const std::string& xml, const std::string& origin);

  const mjModel_* model() const { return model_.get(); }
  const DeviceFigures& figures() const { return figures_; }

 private:
  std::shared_ptr<mjModel_> model_;  // immutable once loaded: runs copy it
  DeviceFigures figures_;
};

/// The built-in device file's text (devices/open_source_leg.xml at build time).
const std::string& open_source_leg_mjcf();

}  // namespace legtune::sim
