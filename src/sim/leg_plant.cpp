#include "legtune/sim/leg_plant.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <vector>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "plant_layout.hpp"

namespace legtune::sim {

namespace {

/// A device file is a few kilobytes of XML.
constexpr FileKind kDeviceModelFileKind{"device model file (MJCF)", std::size_t{1} << 20};

double numeric(const mjModel* m, const std::string& origin, const std::string& name, double min,
               double max) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name.c_str());
  if (id < 0 || m->numeric_size[id] != 1) {
    throw_unexpected(origin, "custom numeric " + name, "one number", "missing");
  }
  const double v = m->numeric_data[m->numeric_adr[id]];
  if (!(v >= min && v <= max)) throw_out_of_bounds(origin, name, v, min, max);
  return v;
}

JointDrive read_drive(const mjModel* m, const std::string& origin, const std::string& joint) {
  JointDrive d;
  d.transmission_ratio = numeric(m, origin, joint + "_transmission_ratio", 1.0, 1000.0);
  d.rotor_inertia_kgm2 = numeric(m, origin, joint + "_rotor_inertia_kgm2", 0.0, 1.0);
  d.motor_damping_Nms_per_rad = numeric(m, origin, joint + "_motor_damping_Nms_per_rad", 0.0, 1.0);
  d.peak_torque_Nm = numeric(m, origin, joint + "_peak_torque_Nm", 1.0, 1000.0);
  d.peak_speed_rad_s = numeric(m, origin, joint + "_peak_speed_rad_s", 0.1, 100.0);
  return d;
}

/// Moment of inertia about the knee axis of everything below it (ankle at 0), from MuJoCo's own
/// mass matrix at the rest pose, without the armature.
double knee_link_inertia(const mjModel* m, const PlantLayout& at) {
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  const double with_armature = d->qM[m->dof_Madr[at.knee_dof]];
  mj_deleteData(d);
  return with_armature - m->dof_armature[at.knee_dof];
}

DeviceFigures read_figures(mjModel* m, const std::string& origin) {
  const PlantLayout at = plant_layout(m, origin);
  DeviceFigures f;
  f.name = m->names;  // the model name comes first
  f.drive = {read_drive(m, origin, "knee"), read_drive(m, origin, "ankle")};
  f.hip_height_excursion_m = numeric(m, origin, "hip_height_excursion_m", 0.0, 0.2);
  const int dofs[2] = {at.knee_dof, at.ankle_dof};
  for (int j = 0; j < 2; ++j) {
    m->dof_armature[dofs[j]] = f.drive[j].armature_kgm2();
    m->dof_damping[dofs[j]] = f.drive[j].damping_Nms_per_rad();
  }
  const double* k = m->jnt_range + 2 * m->dof_jntid[at.knee_dof];
  const double* a = m->jnt_range + 2 * m->dof_jntid[at.ankle_dof];
  f.knee_range_rad = {k[0], k[1]};
  f.ankle_range_rad = {a[0], a[1]};
  f.thigh_length_m = -m->body_pos[3 * at.shank_body + 2];
  f.knee_to_ankle_m = -m->body_pos[3 * at.foot_body + 2];
  f.shank_foot_mass_kg = m->body_subtreemass[at.shank_body];
  f.knee_link_inertia_kgm2 = knee_link_inertia(m, at);
  return f;
}

}  // namespace

const std::string& open_source_leg_mjcf() {
  static const std::string text = detail::builtin_osl_mjcf();
  return text;
}

LegPlant LegPlant::open_source_leg() {
  return from_mjcf(open_source_leg_mjcf(), "devices/open_source_leg.xml (built in)");
}

LegPlant LegPlant::from_file(const std::filesystem::path& path) {
  return from_mjcf(read_file(path, kDeviceModelFileKind), path.string());
}

LegPlant LegPlant::from_mjcf(const std::string& xml, const std::string& origin) {
  // MuJoCo reads MJCF from a file name, so the text goes through its virtual file system.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "device.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw Error(origin + ": cannot hand the model to MuJoCo");
  }
  const int index = mj_findFileVFS(vfs.get(), name);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw Error(origin + ": not a valid MuJoCo model: " + error);
  LegPlant plant;
  plant.model_ = std::shared_ptr<mjModel>(m, mj_deleteModel);
  plant.figures_ = read_figures(m, origin);
  return plant;
}

}  // namespace legtune::sim
