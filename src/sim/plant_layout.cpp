#include "plant_layout.hpp"

#include "legtune/core/error.hpp"

namespace legtune::sim {

namespace {

int find(const mjModel* m, const std::string& origin, mjtObj type, const char* kind,
         const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw_unexpected(origin, std::string(kind) + " " + name, "present", "missing");
  return id;
}

int joint(const mjModel* m, const std::string& origin, const char* name, mjtJoint type) {
  const int id = find(m, origin, mjOBJ_JOINT, "joint", name);
  if (m->jnt_type[id] != type) {
    throw_unexpected(origin, std::string("joint ") + name,
                     type == mjJNT_HINGE ? "a hinge" : "a slide", "another joint type");
  }
  return id;
}

}  // namespace

PlantLayout plant_layout(const mjModel* m, const std::string& origin) {
  PlantLayout p{};
  const int hip = joint(m, origin, "hip_height", mjJNT_SLIDE);
  const int thigh = joint(m, origin, "thigh", mjJNT_HINGE);
  const int knee = joint(m, origin, "knee", mjJNT_HINGE);
  const int ankle = joint(m, origin, "ankle", mjJNT_HINGE);
  p.hip_height_qpos = m->jnt_qposadr[hip];
  p.hip_height_dof = m->jnt_dofadr[hip];
  p.thigh_qpos = m->jnt_qposadr[thigh];
  p.thigh_dof = m->jnt_dofadr[thigh];
  p.knee_qpos = m->jnt_qposadr[knee];
  p.knee_dof = m->jnt_dofadr[knee];
  p.ankle_qpos = m->jnt_qposadr[ankle];
  p.ankle_dof = m->jnt_dofadr[ankle];
  if (m->nv != 4) throw_unexpected(origin, "degrees of freedom", "4", std::to_string(m->nv));
  p.shank_body = find(m, origin, mjOBJ_BODY, "body", "shank");
  p.foot_body = find(m, origin, mjOBJ_BODY, "body", "foot");
  p.ground_geom = find(m, origin, mjOBJ_GEOM, "geom", "ground");
  p.toe_geom = find(m, origin, mjOBJ_GEOM, "geom", "toe");
  p.heel_geom = find(m, origin, mjOBJ_GEOM, "geom", "heel");
  return p;
}

}  // namespace legtune::sim
