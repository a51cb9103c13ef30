#include "engine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "legtune/core/units.hpp"

namespace legtune::sim {

namespace {

constexpr double kControlPeriodS = 0.005;  // the leg's loop: 200 Hz
/// The prescribed joints follow their path as a stiff servo of this bandwidth (rad/s) with the
/// path's acceleration fed forward; with their large armature the shank's reaction moves them by
/// well under a thousandth of a radian.
constexpr double kPrescribedBandwidth = 200.0;

}  // namespace

void HipPath::at(double s, double out[3]) const {
  if (recorded != nullptr) {
    const PeriodicCurve::Point p = recorded->at(s);
    out[0] = p.value;
    out[1] = p.rate;
    out[2] = p.acceleration;
    return;
  }
  if (half_excursion == 0.0) {  // a hip held still (the stance bench): no trigonometry per step
    out[0] = z0 + (z1 - z0) * ((s - s0) / (s1 - s0));
    out[1] = (z1 - z0) / (s1 - s0);
    out[2] = 0.0;
    return;
  }
  // Normative shape: lowest in double support (s = 0.05, 0.55), highest in mid-stance and
  // mid-swing; plus the straight line that puts the toe on the ground at s0 and the heel at s1.
  constexpr double w = 4.0 * std::numbers::pi;
  const auto shape = [&](double x) { return -half_excursion * std::cos(w * (x - 0.05)); };
  const double u = (s - s0) / (s1 - s0);
  const double line0 = z0 - shape(s0), line1 = z1 - shape(s1);
  out[0] = shape(s) + line0 + (line1 - line0) * u;
  out[1] = half_excursion * w * std::sin(w * (s - 0.05)) + (line1 - line0) / (s1 - s0);
  out[2] = half_excursion * w * w * std::cos(w * (s - 0.05));
}

Engine::Engine(const LegPlant& plant, double incline_deg)
    : m_(mj_copyModel(nullptr, plant.model())),
      d_(mj_makeData(m_)),
      at_(plant_layout(m_, plant.figures().name)) {
  // Uphill (+) ground rises ahead: the plane turned about y by −incline; its normal (nx, 0, nz).
  const double g = deg_to_rad(incline_deg);
  nx_ = -std::sin(g);
  nz_ = std::cos(g);
  // The ground's body is turned (MuJoCo recomputes a body's frame every step, not a world geom's).
  const int ground = m_->geom_bodyid[at_.ground_geom];
  double* q = m_->body_quat + 4 * ground;
  q[0] = std::cos(-g / 2);
  q[1] = 0.0;
  q[2] = std::sin(-g / 2);
  q[3] = 0.0;
  for (int i = 0; i < 3; ++i) m_->body_pos[3 * ground + i] = 0.0;
  mj_resetData(m_, d_);  // a mocap ground takes its pose from the data, reset from the model
}

Engine::~Engine() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

double Engine::height(int geom) const {
  const double* p = d_->geom_xpos + 3 * geom;
  return nx_ * p[0] + nz_ * p[2] - m_->geom_size[3 * geom];  // the sphere's lowest point
}

double Engine::foot_contact_force() const {
  double total = 0.0;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if (c.geom1 != at_.ground_geom && c.geom2 != at_.ground_geom) continue;
    mjtNum f[6];
    mj_contactForce(m_, d_, i, f);
    total += std::abs(f[0] * c.frame[2]);  // normal force × its vertical share
  }
  return total;
}

void Engine::pose(double thigh, double knee, double ankle, double hip_z, double& toe,
                  double& heel) {
  d_->qpos[at_.thigh_qpos] = thigh;
  d_->qpos[at_.knee_qpos] = knee;
  d_->qpos[at_.ankle_qpos] = ankle;
  d_->qpos[at_.hip_height_qpos] = hip_z;
  mj_kinematics(m_, d_);
  toe = height(at_.toe_geom);
  heel = height(at_.heel_geom);
}

void Engine::set_state(const TaskStride& st, double s, const HipPath& hip) {
  mj_resetData(m_, d_);
  const double T = st.period_s;
  const double* range_k = m_->jnt_range + 2 * m_->dof_jntid[at_.knee_dof];
  const double* range_a = m_->jnt_range + 2 * m_->dof_jntid[at_.ankle_dof];
  double z[3];
  hip.at(s, z);
  const PeriodicCurve::Point thigh = st.thigh.at(s), knee = st.knee.at(s), ankle = st.ankle.at(s);
  d_->qpos[at_.hip_height_qpos] = z[0];
  d_->qvel[at_.hip_height_dof] = z[1] / T;
  d_->qpos[at_.thigh_qpos] = thigh.value;
  d_->qvel[at_.thigh_dof] = thigh.rate / T;
  d_->qpos[at_.knee_qpos] = std::clamp(knee.value, range_k[0], range_k[1]);
  d_->qvel[at_.knee_dof] = knee.rate / T;
  d_->qpos[at_.ankle_qpos] = std::clamp(ankle.value, range_a[0], range_a[1]);
  d_->qvel[at_.ankle_dof] = ankle.rate / T;
}

void Engine::drive_thigh(const TaskStride& st, double s, const HipPath& hip) {
  const double T = st.period_s;
  constexpr double w = kPrescribedBandwidth;
  const auto servo = [&](int qpos, int dof, double q, double v, double a) {
    const double inertia = d_->qM[m_->dof_Madr[dof]];
    d_->qfrc_applied[dof] =
        inertia * (a + 2.0 * w * (v - d_->qvel[dof]) + w * w * (q - d_->qpos[qpos])) +
        d_->qfrc_bias[dof];
  };
  const PeriodicCurve::Point thigh = st.thigh.at(s);
  servo(at_.thigh_qpos, at_.thigh_dof, thigh.value, thigh.rate / T, thigh.acceleration / (T * T));
  double z[3];
  hip.at(s, z);
  servo(at_.hip_height_qpos, at_.hip_height_dof, z[0], z[1] / T, z[2] / (T * T));
}

void Engine::apply_drives(const LegtuneOutputs& out, const RunSpec& spec, double s,
                          const TaskStride& st, StepSample& sample) {
  const double K[2] = {out.knee_stiffness_Nm_per_rad, out.ankle_stiffness_Nm_per_rad};
  const double B[2] = {out.knee_damping_Nms_per_rad, out.ankle_damping_Nms_per_rad};
  const double eq[2] = {deg_to_rad(out.knee_equilibrium_deg),
                        deg_to_rad(out.ankle_equilibrium_deg)};
  const int qpos[2] = {at_.knee_qpos, at_.ankle_qpos}, dof[2] = {at_.knee_dof, at_.ankle_dof};
  const double moment[2] = {spec.external_torques ? st.knee_moment.value(s) : 0.0,
                            spec.external_torques ? st.ankle_moment.value(s) : 0.0};
  double tau[2];
  bool saturated[2];
  for (int j = 0; j < 2; ++j) {
    const double raw = -K[j] * (d_->qpos[qpos[j]] - eq[j]) - B[j] * d_->qvel[dof[j]];
    tau[j] = std::clamp(raw, -spec.torque_limit_Nm[j], spec.torque_limit_Nm[j]);
    saturated[j] = tau[j] != raw;
    const double external =
        spec.external_torques ? -moment[j] * spec.mass_kg * spec.load_scale : 0.0;
    d_->qfrc_applied[dof[j]] = tau[j] + external;
  }
  sample.knee_torque_Nm = tau[0];
  sample.ankle_torque_Nm = tau[1];
  sample.knee_torque_saturated = saturated[0];
  sample.ankle_torque_saturated = saturated[1];
}

std::vector<StepSample> Engine::run(LoadedLegLibrary& leg, const TaskStride& st,
                                    const RunSpec& spec) {
  const double h = m_->opt.timestep;
  const int steps_per_tick = std::max(1, static_cast<int>(std::lround(kControlPeriodS / h)));
  const double T = st.period_s, stride_start = spec.stride_start_s;
  if (spec.contact) {
    m_->opt.disableflags &= ~mjDSBL_CONTACT;
  } else {
    m_->opt.disableflags |= mjDSBL_CONTACT;
  }
  set_state(st, (spec.t_start_s - stride_start) / T, spec.hip);
  std::vector<StepSample> samples;
  samples.reserve(static_cast<std::size_t>((spec.t_end_s - spec.t_start_s) / h) + 2);
  LegtuneOutputs out{};
  double load = 0.0;
  for (long n = 0;; ++n) {
    const double t = spec.t_start_s + static_cast<double>(n) * h;
    if (t > spec.t_end_s + 1e-9) break;
    const double s = (t - stride_start) / T;
    mj_step1(m_, d_);
    StepSample sample{};
    sample.tick = n % steps_per_tick == 0;
    if (sample.tick) {
      LegtuneInputs in = recorded_inputs(st, s, spec.mass_kg, spec.load_scale, gravity());
      in.knee_angle_deg = rad_to_deg(d_->qpos[at_.knee_qpos]);
      in.ankle_angle_deg = rad_to_deg(d_->qpos[at_.ankle_qpos]);
      in.knee_velocity_deg_s = rad_to_deg(d_->qvel[at_.knee_dof]);
      in.ankle_velocity_deg_s = rad_to_deg(d_->qvel[at_.ankle_dof]);
      in.thigh_angle_deg = rad_to_deg(d_->qpos[at_.thigh_qpos]);
      in.thigh_velocity_deg_s = rad_to_deg(d_->qvel[at_.thigh_dof]);
      if (spec.contact) in.load_N = load;
      out = leg.step(in);
      sample.inputs = in;
    }
    sample.outputs = out;
    sample.time_s = t;
    sample.true_phase = s;
    sample.thigh_rad = d_->qpos[at_.thigh_qpos];
    sample.knee_rad = d_->qpos[at_.knee_qpos];
    sample.knee_rad_s = d_->qvel[at_.knee_dof];
    sample.ankle_rad = d_->qpos[at_.ankle_qpos];
    sample.ankle_rad_s = d_->qvel[at_.ankle_dof];
    sample.toe_height_m = height(at_.toe_geom);
    sample.heel_height_m = height(at_.heel_geom);
    drive_thigh(st, s, spec.hip);
    apply_drives(out, spec, s, st, sample);
    mj_step2(m_, d_);
    load = spec.contact ? foot_contact_force() : 0.0;
    sample.contact_N = load;
    samples.push_back(sample);
  }
  return samples;
}

std::vector<StepSample> Engine::passive(double thigh_rad, double knee_rad, double duration_s,
                                        bool damping, bool lock_ankle,
                                        std::vector<double>* energy) {
  m_->opt.disableflags |= mjDSBL_CONTACT;
  m_->opt.enableflags |= mjENBL_ENERGY;
  if (!damping) {
    for (int i = 0; i < m_->nv; ++i) m_->dof_damping[i] = 0.0;
  }
  // A rigid ankle: so heavy that the foot turns with the shank (its angle stays ~1e-6 rad).
  if (lock_ankle) m_->dof_armature[at_.ankle_dof] = 1e9;
  mj_resetData(m_, d_);
  d_->qpos[at_.thigh_qpos] = thigh_rad;
  d_->qpos[at_.knee_qpos] = knee_rad;
  std::vector<StepSample> samples;
  const double h = m_->opt.timestep;
  for (long n = 0; static_cast<double>(n) * h <= duration_s; ++n) {
    mj_step1(m_, d_);
    StepSample sample{};
    sample.time_s = static_cast<double>(n) * h;
    sample.knee_rad = d_->qpos[at_.knee_qpos];
    sample.knee_rad_s = d_->qvel[at_.knee_dof];
    sample.ankle_rad = d_->qpos[at_.ankle_qpos];
    if (energy) energy->push_back(d_->energy[0] + d_->energy[1]);
    // The thigh held still by its stiff servo.
    for (const int dof : {at_.thigh_dof, at_.hip_height_dof}) {
      const bool thigh = dof == at_.thigh_dof;
      const int qpos = thigh ? at_.thigh_qpos : at_.hip_height_qpos;
      const double target = thigh ? thigh_rad : 0.0;
      constexpr double w = kPrescribedBandwidth;
      d_->qfrc_applied[dof] = d_->qM[m_->dof_Madr[dof]] *
                                  (-2.0 * w * d_->qvel[dof] + w * w * (target - d_->qpos[qpos])) +
                              d_->qfrc_bias[dof];
    }
    mj_step2(m_, d_);
    samples.push_back(sample);
  }
  return samples;
}

LegtuneInputs recorded_inputs(const TaskStride& st, double s, double mass_kg, double load_scale,
                              double gravity) {
  const double T = st.period_s;
  const PeriodicCurve::Point knee = st.knee.at(s), ankle = st.ankle.at(s), thigh = st.thigh.at(s);
  LegtuneInputs in{};
  in.knee_angle_deg = rad_to_deg(knee.value);
  in.ankle_angle_deg = rad_to_deg(ankle.value);
  in.knee_velocity_deg_s = rad_to_deg(knee.rate / T);
  in.ankle_velocity_deg_s = rad_to_deg(ankle.rate / T);
  in.thigh_angle_deg = rad_to_deg(thigh.value);
  in.thigh_velocity_deg_s = rad_to_deg(thigh.rate / T);
  in.load_N = std::max(0.0, st.vertical_grf.value(s)) * mass_kg * gravity * load_scale;
  in.speed_mps = st.task.speed_mps;
  in.incline_deg = st.task.incline_deg;
  in.dt_s = kControlPeriodS;
  in.mode_request = LEGTUNE_REQUEST_WALK;
  return in;
}

namespace {

/// The control ticks at t = k · period before t_s (the warm-up's loop condition).
long ticks_before(double t_s) {
  long n = 0;
  while (static_cast<double>(n) * kControlPeriodS < t_s - 1e-9) ++n;
  return n;
}

}  // namespace

void warm_up(LoadedLegLibrary& leg, const TaskStride& st, double mass_kg, double gravity,
             double checkpoint_s, double t_end_s) {
  const long end = ticks_before(t_end_s);
  LoadedLegLibrary::Checkpoint checkpoint{&st, mass_kg, gravity, ticks_before(checkpoint_s)};
  long k = 0;
  if (checkpoint.ticks <= end && leg.restore(checkpoint)) {
    k = checkpoint.ticks;
  } else {
    leg.restart();
  }
  for (;; ++k) {
    if (k == checkpoint.ticks && !leg.holds(checkpoint)) leg.save(checkpoint);
    if (k >= end) break;
    const double t = static_cast<double>(k) * kControlPeriodS;
    leg.step(recorded_inputs(st, t / st.period_s, mass_kg, 1.0, gravity));
  }
}

}  // namespace legtune::sim
