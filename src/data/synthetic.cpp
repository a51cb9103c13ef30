#include "legtune/data/synthetic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "legtune/core/units.hpp"

// Synthetic population. Every number below is a modelling choice documented, with its source, in
// docs/synthetic-population.md. Curves are sums of smooth bumps on a canonical phase u whose toe-off
// sits at 61 %; each stride's phase s is warped onto u so that its own toe-off lands there.

namespace legtune::data {
namespace {

// ---- Deterministic randomness (own generator: std distributions differ between libraries) ----

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {  // Box–Muller
    const double u1 = std::max(uniform(), 1e-300);
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
  /// An independent stream for a named part, so adding draws in one part leaves others unchanged.
  Rng fork(std::uint64_t tag) const { return Rng(state_ ^ (tag * 0xD1B54A32D192ED03ull)); }

 private:
  std::uint64_t state_;
};

// ---- Shape primitives ----

constexpr double kCanonicalToeOff = 0.61;

/// Non-periodic asymmetric Gaussian bump (sit-stand time).
double bump_open(double t, double mu, double left, double right) {
  const double d = t - mu;
  const double w = d < 0 ? left : right;
  return std::exp(-d * d / (2 * w * w));
}

/// Periodic asymmetric Gaussian bump centred at mu, widths left/right (phase units): the sum of
/// its images one period either side, so that wide bumps stay smooth where the tails of
/// neighbouring periods meet (a bump cut at half a period has a kink there).
double bump(double u, double mu, double left, double right) {
  const double x = u - std::floor(u);
  const double reach = 8.0 * std::max(left, right);  // exp(−32): images beyond add nothing
  double sum = 0.0;
  for (double image : {x - 1.0, x, x + 1.0}) {
    if (std::abs(image - mu) < reach) sum += bump_open(image, mu, left, right);
  }
  return sum;
}

/// Quintic smoothstep from 0 at a to 1 at b (C², flat ends).
double smoothstep(double t, double a, double b) {
  const double x = std::clamp((t - a) / (b - a), 0.0, 1.0);
  return x * x * x * (x * (6 * x - 15) + 10);
}

/// Soft stance window on canonical phase: ~1 in stance, ~0 in swing.
double stance_window(double u) {
  return smoothstep(u, -0.02, 0.02) * (1.0 - smoothstep(u, kCanonicalToeOff - 0.03,
                                                        kCanonicalToeOff + 0.02));
}

double pos(double x) { return std::max(x, 0.0); }

// ---- Normative walking (degrees and N·m/kg), after Winter 1991 and Schwartz et al. 2008 for
// level ground; slope effects after McIntosh et al. 2006 and Lay et al. 2006; speed effects after
// Schwartz et al. 2008. ----

double knee_angle_deg(double u, double v, double g) {
  const double loading = 14.0 + 6.0 * (v - 1.0) + 0.9 * pos(-g);
  const double swing = 56.0 + 8.0 * (v - 1.0) + 0.4 * g;
  const double uphill_contact = 1.5 * pos(g);
  return 4.0 + loading * bump(u, 0.14, 0.06, 0.07) + swing * bump(u, 0.72, 0.10, 0.08) +
         uphill_contact * bump(u, 0.02, 0.12, 0.12);
}

double ankle_angle_deg(double u, double v, double g) {
  const double dorsi = 10.0 + 0.6 * g;
  const double plantar = 17.0 + 5.0 * (v - 1.0);
  return -4.0 * bump(u, 0.06, 0.03, 0.04) + dorsi * bump(u, 0.45, 0.17, 0.07) -
         plantar * bump(u, 0.66, 0.04, 0.07) + 0.3 * g * bump(u, 0.02, 0.08, 0.08);
}

double hip_angle_deg(double u, double v, double g) {
  const double range = 1.0 + 0.15 * (v - 1.0);
  return range * (32.0 * bump(u, 0.92, 0.20, 0.25) - 12.0 * bump(u, 0.52, 0.15, 0.12)) +
         1.2 * pos(g) * bump(u, 0.95, 0.30, 0.30) + 0.5 * g;
}

/// Global thigh angle: hip flexion less the pelvis' anterior tilt (~8°, more uphill).
double thigh_angle_deg(double u, double v, double g) {
  return hip_angle_deg(u, v, g) - 8.0 - 0.3 * g - 1.5 * std::sin(4 * kPi * u);
}

double ankle_moment(double u, double v, double g) {
  const double plantar = 1.45 + 0.25 * (v - 1.0) + 0.02 * g;
  return 0.12 * bump(u, 0.05, 0.03, 0.04) - plantar * bump(u, 0.49, 0.15, 0.045);
}

double knee_moment(double u, double v, double g) {
  const double extensor = 0.55 + 0.2 * (v - 1.0) + 0.045 * pos(-g) + 0.02 * pos(g);
  return 0.10 * bump(u, 0.02, 0.02, 0.02) - extensor * bump(u, 0.12, 0.05, 0.06) +
         (0.25 - 0.01 * std::abs(g)) * bump(u, 0.40, 0.08, 0.08) -
         0.15 * bump(u, 0.56, 0.03, 0.03) + 0.20 * bump(u, 0.92, 0.04, 0.04);
}

double hip_moment(double u, double v, double g) {
  const double extensor = 0.8 + 0.2 * (v - 1.0) + 0.06 * pos(g);
  const double flexor = 0.75 + 0.15 * (v - 1.0) - 0.02 * g;
  return -extensor * bump(u, 0.06, 0.06, 0.08) + flexor * bump(u, 0.50, 0.12, 0.07) -
         0.15 * bump(u, 0.95, 0.04, 0.04);
}

double vertical_grf(double u) {
  if (u >= kCanonicalToeOff) return 0.0;
  const double r = u / kCanonicalToeOff;
  const double mid = std::exp(-(r - 0.5) * (r - 0.5) / (2 * 0.12 * 0.12));
  return 1.28 * std::pow(std::sin(kPi * r), 0.4) * (1.0 - 0.35 * mid);
}

double walking_mean(Channel c, double u, double v, double g) {
  switch (c) {
    case Channel::kHipAngle: return deg_to_rad(hip_angle_deg(u, v, g));
    case Channel::kKneeAngle: return deg_to_rad(knee_angle_deg(u, v, g));
    case Channel::kAnkleAngle: return deg_to_rad(ankle_angle_deg(u, v, g));
    case Channel::kThighAngle: return deg_to_rad(thigh_angle_deg(u, v, g));
    case Channel::kHipMoment: return hip_moment(u, v, g);
    case Channel::kKneeMoment: return knee_moment(u, v, g);
    case Channel::kAnkleMoment: return ankle_moment(u, v, g);
    case Channel::kVerticalGrf: return vertical_grf(u);
  }
  return 0.0;
}

// ---- Individual deviations ----

/// A smooth deviation: a few random bumps, plus an amplitude scale and a timing shift of the mean.
struct Deviation {
  std::array<double, 3> mu{}, width{}, amplitude{};
  double scale = 0.0;
  double shift = 0.0;
};

Deviation draw_deviation(Rng& rng, double bump_size, double scale_size, double shift_size) {
  Deviation d;
  for (std::size_t m = 0; m < 3; ++m) {
    d.mu[m] = rng.uniform();
    d.width[m] = rng.uniform(0.04, 0.10);
    d.amplitude[m] = bump_size * rng.normal();
  }
  d.scale = scale_size * rng.normal();
  d.shift = shift_size * rng.normal();
  return d;
}

double bump_sum(const Deviation& d, double u) {
  double sum = 0.0;
  for (std::size_t m = 0; m < 3; ++m) sum += d.amplitude[m] * bump(u, d.mu[m], d.width[m], d.width[m]);
  return sum;
}

/// Per-channel deviation sizes: bumps (SI units), amplitude scale (fraction), timing (phase), how
/// much larger than average this channel's task-specific deviations are, and how much larger again
/// their bumps are (the knee moment's task deviations are mostly of shape, not of size or timing).
/// The sizes are calibrated to the paper's Appendix table (docs/synthetic-population.md).
struct DeviationSize {
  double bumps, scale, shift, task_factor, task_bump_factor = 1.0;
};

DeviationSize personal_size(Channel c) {
  switch (c) {
    case Channel::kHipAngle:
    case Channel::kKneeAngle: return {deg_to_rad(3.0), 0.06, 0.008, 1.0};
    case Channel::kAnkleAngle: return {deg_to_rad(4.6), 0.07, 0.009, 1.2};
    // Ankle torque deviations are mostly carried by the angle through the stance impedance law
    // (couple_torque_to_angle), so the pooled stance fit stays within the paper's 5 % at the ankle.
    case Channel::kAnkleMoment: return {0.025, 0.03, 0.002, 1.0};
    case Channel::kKneeMoment: return {0.09, 0.18, 0.006, 1.4, 3.3};
    case Channel::kHipMoment: return {0.14, 0.17, 0.009, 1.85};
    default: return {0.0, 0.0, 0.0, 1.0};
  }
}

/// Task-specific deviations grow with slope (the paper found incline, not speed, significant).
double task_deviation_factor(double incline_deg) { return 0.25 + 0.05 * std::abs(incline_deg); }

/// Of a task's deviation, the part a subject shares across speeds at one slope, and the part that
/// is the task's own: an individual's gait at 1.0 and 1.2 m/s uphill looks alike.
constexpr double kSlopeSharedPart = 0.9;
constexpr double kTaskOwnPart = 0.45;

/// Where a moment's deviation bumps act: stance (the hip also in swing). The knee's bumps are held
/// off its loading-response extensor peak (centre 13 %), whose individual and task variation is of
/// size and timing (the scale and shift terms): a bump there could turn it into a flexor moment,
/// which no walking person shows and which the loaders' sign check flags.
double moment_window(Channel c, double u) {
  const double w = stance_window(u);
  if (c == Channel::kHipMoment) return 0.3 + 0.7 * w;
  if (c == Channel::kKneeMoment) return w * (1.0 - bump(u, 0.13, 0.08, 0.08));
  return w;
}

struct Warp {
  double toe_off;
  /// Canonical phase of stride phase s: s + (0.61 − toe_off)·sin²(πs)/sin²(π·toe_off).
  double operator()(double s) const {
    const double w = std::pow(std::sin(kPi * s), 2) / std::pow(std::sin(kPi * toe_off), 2);
    return s + (kCanonicalToeOff - toe_off) * w;
  }
};

}  // namespace

SyntheticImpedance synthetic_stance_impedance(Joint joint, double stance_fraction) {
  const double x = std::clamp(stance_fraction, 0.0, 1.0);
  if (joint == Joint::kAnkle) return {2.5 + 4.0 * x, 0.03};
  return {3.0 - 1.5 * x, 0.04};
}

namespace {

struct SubjectTraits {
  std::array<Deviation, kChannelCount> personal;
  double stride_time_factor;
  double toe_off_offset;
};

struct WalkContext {
  const SyntheticSettings& settings;
  double v, g;
};

/// The change one deviation makes to one channel at canonical phase u, where the mean is `mean`
/// (before the individuality scale): amplitude scale and timing shift of the mean, plus its bumps.
double deviation_at(Channel c, double u, double mean, const WalkContext& ctx, const Deviation& d) {
  const double window = is_moment(c) ? moment_window(c, u) : 1.0;
  return d.scale * mean + walking_mean(c, u + d.shift, ctx.v, ctx.g) - mean +
         bump_sum(d, u) * window;
}

/// Weight of the ankle's impedance coupling at stance fraction x: 1 until 80 % of stance, 0 at
/// 97 %. In push-off the ankle plantarflexes while its torque is high (it does positive work, it
/// is no spring): an earlier or deeper plantarflexion must not turn into a dorsiflexor torque,
/// which δτ = −K·δθ with the late-stance K would make of it.
double push_off_taper(double stance_fraction) {
  return 1.0 - smoothstep(stance_fraction, 0.80, 0.97);
}

void add_stride_noise(Rng& rng, double scale, Curve& x, double size) {
  const Deviation d = draw_deviation(rng, size * scale, 0.0, 0.0);
  for (std::size_t k = 0; k < kPhasePoints; ++k) x[static_cast<int>(k)] += bump_sum(d, phase_at(k));
}

/// Stance torque variation that follows the angle variation through the generator's impedance
/// law: δτ = −K·δθ − B·δθ̇, so pooled strides carry information about K and B. At the ankle the law
/// fades out over the last fifth of stance (push-off, `push_off_taper`).
void couple_torque_to_angle(Joint joint, const Curve& angle, const Curve& mean_angle, double T,
                            double toe_off, Curve& torque) {
  const int n = static_cast<int>(kPhasePoints);
  const double ds = 1.0 / n;
  for (int k = 0; k < n; ++k) {
    const double s = phase_at(static_cast<std::size_t>(k));
    if (s >= toe_off) break;
    const int kp = (k + 1) % n, km = (k + n - 1) % n;
    const double dtheta = angle[k] - mean_angle[k];
    const double ddot = ((angle[kp] - mean_angle[kp]) - (angle[km] - mean_angle[km])) / (2 * ds * T);
    const auto imp = synthetic_stance_impedance(joint, s / toe_off);
    const double taper = joint == Joint::kAnkle ? push_off_taper(s / toe_off) : 1.0;
    const double w = stance_window(s / toe_off * kCanonicalToeOff) * taper;
    torque[k] += w * (-imp.stiffness_Nm_per_rad_kg * dtheta - imp.damping_Nms_per_rad_kg * ddot);
  }
}

/// A channel sampled on a fine periodic grid of canonical phase; strides read it through their
/// own phase warp by linear interpolation (error < 0.02° at the sharpest peak), which keeps
/// generation of the whole population well under a second.
struct PeriodicTable {
  static constexpr int kPoints = 300;
  std::array<double, kPoints> values{};
  double at(double u) const {
    const double pos = (u - std::floor(u)) * kPoints;
    const int i = static_cast<int>(pos) % kPoints;
    const double t = pos - std::floor(pos);
    return (1.0 - t) * values[static_cast<std::size_t>(i)] +
           t * values[static_cast<std::size_t>((i + 1) % kPoints)];
  }
};

using ChannelTables = std::array<PeriodicTable, kChannelCount>;

struct CanonicalTables {
  ChannelTables mean, deviated;
};

/// One subject's walking task before its strides are drawn, tabulated on canonical phase: the
/// normative mean, the subject's personal deviation, the deviation it shares with its other speeds
/// at this slope, and the task's own.
struct WalkingDraw {
  double v = 0.0, g = 0.0;
  int strides = 0;
  ChannelTables mean, personal, slope, own;
  Rng stride_rng{0};
};

WalkingDraw draw_walking_task(const SubjectTraits& traits, double v, double g, Rng rng,
                              Rng slope_rng, const SyntheticSettings& settings) {
  WalkingDraw w;
  w.v = v;
  w.g = g;
  w.strides = std::max(2, settings.strides_per_walking_task - 2 + static_cast<int>(rng.next() % 5));
  Rng task_rng = rng.fork(1);
  std::array<Deviation, kChannelCount> slope_dev, task_dev;
  const double f = task_deviation_factor(g);
  for (Channel c : kAllChannels) {
    const auto sz = personal_size(c);
    const double fs = f * sz.task_factor * kSlopeSharedPart;
    const double ft = f * sz.task_factor * kTaskOwnPart;
    const double bumps = sz.bumps * sz.task_bump_factor;
    slope_dev[index_of(c)] = draw_deviation(slope_rng, fs * bumps, fs * sz.scale, fs * sz.shift);
    task_dev[index_of(c)] = draw_deviation(task_rng, ft * bumps, ft * sz.scale, ft * sz.shift);
  }
  const WalkContext ctx{settings, v, g};
  for (Channel c : kAllChannels) {
    const std::size_t ci = index_of(c);
    for (int i = 0; i < PeriodicTable::kPoints; ++i) {
      const double u = static_cast<double>(i) / PeriodicTable::kPoints;
      const auto slot = static_cast<std::size_t>(i);
      const double mean = walking_mean(c, u, v, g);
      w.mean[ci].values[slot] = mean;
      w.personal[ci].values[slot] = deviation_at(c, u, mean, ctx, traits.personal[ci]);
      w.slope[ci].values[slot] = deviation_at(c, u, mean, ctx, slope_dev[ci]);
      w.own[ci].values[slot] = deviation_at(c, u, mean, ctx, task_dev[ci]);
    }
  }
  w.stride_rng = rng.fork(2);
  return w;
}

/// Centres the slope-shared deviations of one task over the subjects. They are the subject × slope
/// interaction, which averages to zero over the population by definition: the normative slope
/// effects (from the literature) are the population's. Left uncentred, ten subjects' draws add a
/// per-slope offset common to all three speeds that the fit's incline functions must chase
/// (degree 3 over five inclines then extrapolates a held-out edge slope badly). The task's own
/// deviations stay as drawn: their ten-subject mean is the sampling wobble of real task means.
void centre_slope_deviations(std::vector<WalkingDraw*>& draws) {
  if (draws.empty()) return;
  ChannelTables mean{};
  for (const WalkingDraw* d : draws) {
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      for (std::size_t i = 0; i < PeriodicTable::kPoints; ++i) {
        mean[c].values[i] += d->slope[c].values[i] / static_cast<double>(draws.size());
      }
    }
  }
  for (WalkingDraw* d : draws) {
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      for (std::size_t i = 0; i < PeriodicTable::kPoints; ++i) {
        d->slope[c].values[i] -= mean[c].values[i];
      }
    }
  }
}

/// The task's mean tables and the subject's deviated ones (mean + scaled personal, slope and own
/// deviations).
CanonicalTables walking_tables(const WalkingDraw& draw, double scale) {
  CanonicalTables tables;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    tables.mean[c] = draw.mean[c];
    for (std::size_t i = 0; i < PeriodicTable::kPoints; ++i) {
      tables.deviated[c].values[i] =
          draw.mean[c].values[i] +
          scale * (draw.personal[c].values[i] + draw.slope[c].values[i] + draw.own[c].values[i]);
    }
  }
  return tables;
}

/// One stride of duration T with toe-off at `to`: the tables warped to it, stride noise, the
/// thigh following the hip, torque coupled to angle, and the force zero in swing. Draws from
/// `rng` in a fixed order, so a seed gives the same population.
std::array<Curve, kChannelCount> walking_stride(const CanonicalTables& tables, double T, double to,
                                                Rng& rng, double noise) {
  const Warp warp{to};
  Curve u;
  for (std::size_t k = 0; k < kPhasePoints; ++k) u[static_cast<int>(k)] = warp(phase_at(k));
  std::array<Curve, kChannelCount> x;
  std::array<Curve, kChannelCount> mean;
  for (Channel c : kAllChannels) {
    for (int k = 0; k < static_cast<int>(kPhasePoints); ++k) {
      x[index_of(c)][k] = tables.deviated[index_of(c)].at(u[k]);
      mean[index_of(c)][k] = tables.mean[index_of(c)].at(u[k]);
    }
  }
  for (Channel c : {Channel::kHipAngle, Channel::kKneeAngle, Channel::kAnkleAngle}) {
    add_stride_noise(rng, noise, x[index_of(c)], deg_to_rad(1.2));
  }
  // The thigh follows the hip (same stride), plus its own small pelvis motion.
  x[index_of(Channel::kThighAngle)] +=
      x[index_of(Channel::kHipAngle)] - mean[index_of(Channel::kHipAngle)];
  add_stride_noise(rng, noise, x[index_of(Channel::kThighAngle)], deg_to_rad(0.5));
  for (Channel c : {Channel::kHipMoment, Channel::kKneeMoment, Channel::kAnkleMoment}) {
    add_stride_noise(rng, noise, x[index_of(c)], c == Channel::kHipMoment ? 0.04 : 0.015);
  }
  for (Joint jt : kProsthesisJoints) {
    couple_torque_to_angle(jt, x[index_of(angle_channel(jt))], mean[index_of(angle_channel(jt))], T,
                           to, x[index_of(moment_channel(jt))]);
  }
  Curve& grf = x[index_of(Channel::kVerticalGrf)];
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    const int i = static_cast<int>(k);
    grf[i] = phase_at(k) < to ? grf[i] * (1.0 + 0.03 * noise * rng.normal()) : 0.0;
  }
  return x;
}

Trial make_walking_trial(std::size_t subject, const SubjectTraits& traits, WalkingDraw& draw,
                         const SyntheticSettings& settings) {
  const double v = draw.v, g = draw.g;
  const int strides = draw.strides;
  Trial t;
  t.subject = subject;
  t.task = walking_task(v, g);
  for (auto& block : t.channels) block.resize(static_cast<int>(kPhasePoints), strides);
  t.stride_duration_s.resize(strides);
  t.toe_off_phase.resize(strides);
  const CanonicalTables tables = walking_tables(draw, settings.individuality_scale);
  const double noise = settings.stride_noise_scale;
  Rng& stride_rng = draw.stride_rng;
  for (int j = 0; j < strides; ++j) {
    const double T = estimated_stride_duration_s(v) * traits.stride_time_factor *
                     (1.0 + 0.015 * noise * stride_rng.normal());
    const double to = std::clamp(estimated_toe_off_phase(v) + traits.toe_off_offset +
                                     0.003 * noise * stride_rng.normal(),
                                 0.5, 0.7);
    const std::array<Curve, kChannelCount> x = walking_stride(tables, T, to, stride_rng, noise);
    for (Channel c : kAllChannels) t.channels[index_of(c)].col(j) = x[index_of(c)];
    t.stride_duration_s[j] = T;
    t.toe_off_phase[j] = detect_toe_off(x[index_of(Channel::kVerticalGrf)]).value_or(to);
  }
  return t;
}

// ---- Sit-stand (after Schenkman et al. 1990 and Welker et al. 2023): normalized time t ∈ [0, 1)
// over one motion; sit-to-stand rises between t = 0.08 and 0.92. ----

struct SitStandShape {
  double knee_deg, hip_deg, ankle_deg, thigh_deg, knee_m, hip_m, ankle_m, grf;
};

SitStandShape sit_to_stand_shape(double t, double peak_knee_moment) {
  const double p = smoothstep(t, 0.08, 0.92);
  const double lean = bump_open(t, 0.35, 0.12, 0.15);
  SitStandShape s{};
  s.thigh_deg = 88.0 * (1.0 - p) + 2.0;
  s.knee_deg = 92.0 * (1.0 - p) + 3.0;
  s.hip_deg = 0.95 * s.thigh_deg + 25.0 * lean - 2.0;
  s.ankle_deg = 12.0 * (1.0 - p) + 2.0 + 6.0 * bump_open(t, 0.35, 0.10, 0.10);
  s.knee_m = -peak_knee_moment * bump_open(t, 0.40, 0.10, 0.14) - 0.05;
  s.hip_m = -0.9 * bump_open(t, 0.35, 0.10, 0.15);
  s.ankle_m = -0.35 * bump_open(t, 0.45, 0.15, 0.20) - 0.10 * p;
  s.grf = 0.15 + 0.35 * p + 0.12 * bump_open(t, 0.38, 0.08, 0.10);
  return s;
}

/// Stand-to-sit: the rise played backwards in position, with its own, later and longer, braking
/// knee moment (eccentric extensors before seat contact).
SitStandShape stand_to_sit_shape(double t, double peak_knee_moment) {
  SitStandShape s = sit_to_stand_shape(1.0 - t, peak_knee_moment);
  s.knee_m = -0.85 * peak_knee_moment * bump_open(t, 0.65, 0.18, 0.10) - 0.05;
  s.hip_m = -0.7 * bump_open(t, 0.62, 0.15, 0.12);
  return s;
}

Trial make_sit_stand_trial(std::size_t subject, Activity activity, Rng rng,
                           const SyntheticSettings& settings) {
  const int reps = std::max(2, settings.repetitions_per_sit_stand);
  Trial t;
  t.subject = subject;
  t.task = sit_stand_task(activity);
  for (auto& block : t.channels) block.resize(static_cast<int>(kPhasePoints), reps);
  t.stride_duration_s.resize(reps);
  t.toe_off_phase = Eigen::VectorXd::Constant(reps, std::nan(""));
  const double ind = settings.individuality_scale, noise = settings.stride_noise_scale;
  const double person_peak = 0.95 + 0.08 * ind * rng.normal();
  const double person_time = 2.0 * (1.0 + 0.12 * ind * rng.normal());
  for (int j = 0; j < reps; ++j) {
    const double peak = person_peak * (1.0 + 0.04 * noise * rng.normal());
    const double lag = 0.01 * noise * rng.normal();
    t.stride_duration_s[j] = std::clamp(person_time * (1.0 + 0.06 * noise * rng.normal()), 1.5, 3.0);
    for (std::size_t k = 0; k < kPhasePoints; ++k) {
      const double tt = std::clamp(phase_at(k) + lag, 0.0, 1.0);
      const SitStandShape s = activity == Activity::kSitToStand ? sit_to_stand_shape(tt, peak)
                                                                 : stand_to_sit_shape(tt, peak);
      const int i = static_cast<int>(k);
      t.channels[index_of(Channel::kKneeAngle)](i, j) = deg_to_rad(s.knee_deg);
      t.channels[index_of(Channel::kHipAngle)](i, j) = deg_to_rad(s.hip_deg);
      t.channels[index_of(Channel::kAnkleAngle)](i, j) = deg_to_rad(s.ankle_deg);
      t.channels[index_of(Channel::kThighAngle)](i, j) = deg_to_rad(s.thigh_deg);
      t.channels[index_of(Channel::kKneeMoment)](i, j) = s.knee_m;
      t.channels[index_of(Channel::kHipMoment)](i, j) = s.hip_m;
      t.channels[index_of(Channel::kAnkleMoment)](i, j) = s.ankle_m;
      t.channels[index_of(Channel::kVerticalGrf)](i, j) = s.grf;
    }
  }
  return t;
}

std::string subject_id(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "AB%02d", i + 1);
  return buf;
}

}  // namespace

Dataset generate_synthetic_population(const SyntheticSettings& settings) {
  Rng root(settings.seed);
  std::vector<Subject> subjects;
  std::vector<SubjectTraits> traits_of;
  std::vector<std::vector<WalkingDraw>> walks;  // [subject][task]
  std::vector<Rng> subject_rng;
  for (int i = 0; i < settings.subject_count; ++i) {
    Rng rng = root.fork(1000 + static_cast<std::uint64_t>(i));
    const double spread = settings.subject_count > 1 ? i / double(settings.subject_count - 1) : 0.5;
    subjects.push_back({subject_id(i), 55.0 + 40.0 * spread});
    SubjectTraits traits;
    Rng person = rng.fork(7);
    for (Channel c : kAllChannels) {
      const auto sz = personal_size(c);
      traits.personal[index_of(c)] = draw_deviation(person, sz.bumps, sz.scale, sz.shift);
    }
    traits.stride_time_factor = 1.0 + 0.05 * person.normal();
    traits.toe_off_offset = 0.008 * person.normal();
    std::uint64_t tag = 100;
    walks.emplace_back();
    for (double v : settings.speeds_mps) {
      std::uint64_t slope_tag = 5000;
      for (double g : settings.inclines_deg) {
        walks.back().push_back(
            draw_walking_task(traits, v, g, rng.fork(++tag), rng.fork(++slope_tag), settings));
      }
    }
    traits_of.push_back(traits);
    subject_rng.push_back(rng);
  }
  const std::size_t task_count = settings.speeds_mps.size() * settings.inclines_deg.size();
  for (std::size_t t = 0; t < task_count; ++t) {
    std::vector<WalkingDraw*> draws;
    for (auto& w : walks) draws.push_back(&w[t]);
    centre_slope_deviations(draws);
  }
  std::vector<Trial> trials;
  for (std::size_t i = 0; i < walks.size(); ++i) {
    for (WalkingDraw& w : walks[i]) {
      trials.push_back(make_walking_trial(i, traits_of[i], w, settings));
    }
    std::uint64_t tag = 100 + task_count;
    for (Activity a : {Activity::kSitToStand, Activity::kStandToSit}) {
      trials.push_back(make_sit_stand_trial(i, a, subject_rng[i].fork(++tag), settings));
    }
  }
  Dataset data(std::move(subjects), std::move(trials),
               "synthetic (seed " + std::to_string(settings.seed) + ")", true);
  data.add_note(kSyntheticLabel);
  return data;
}

}  // namespace legtune::data
