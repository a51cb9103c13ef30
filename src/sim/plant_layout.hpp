#pragma once
#include <mujoco/mujoco.h>

#include <string>

// Where the bodies, joints and geoms the benches use sit in a loaded device model (ids and
// addresses). Private to src/sim.

namespace legtune::sim {

namespace detail {
/// The built-in device file's text (generated at build time from devices/open_source_leg.xml).
const char* builtin_osl_mjcf();
}  // namespace detail

struct PlantLayout {
  int hip_height_qpos, hip_height_dof, thigh_qpos, thigh_dof;
  int knee_qpos, knee_dof, ankle_qpos, ankle_dof;
  int shank_body, foot_body;
  int ground_geom, toe_geom, heel_geom;
};

/// Throws legtune::Error naming `origin` and the first element missing or of the wrong kind.
PlantLayout plant_layout(const mjModel* m, const std::string& origin);

}  // namespace legtune::sim
