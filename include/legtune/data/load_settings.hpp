#pragma once
#include <map>
#include <optional>
#include <string>
#include <string_view>

// How the file loaders (CSV, Reznick 2021 Normalized.mat) turn what a file stores into the data
// model. Every choice a loader makes that the file does not dictate is a named setting here, with
// a unit-bearing default, and the loader records in Dataset::notes() which one it used.

namespace legtune::data {

/// Sign convention of the sagittal angles and moments stored in a Normalized.mat file. Versions of
/// third-party conversion code for that data set disagree (see docs/data-formats.md): one negates
/// the knee angle and knee moment, a later one negates the hip and knee moments. The loader applies
/// the chosen negation and then checks the result against legtune's sign convention (sign_check.hpp).
enum class MatSignConvention {
  kAsStored,                  ///< the file already follows legtune's sign convention: nothing is negated
  kNegateKneeAngleAndMoment,  ///< negate the sagittal knee angle and the knee moment
  kNegateHipAndKneeMoments,   ///< negate the sagittal hip and knee moments
};

/// What to do with a stride that has NaN or Inf samples in a channel it has.
enum class NonFiniteStrides {
  kError,  ///< the load fails with an error naming the file, field and stride
  kDrop,   ///< the stride is left out and a note says how many were dropped
};

/// Physiological plausibility of loaded data, in the units of the files (degrees, N*m/kg, body
/// weights, kg). Values outside are not a person walking or rising but a corrupt or mis-scaled
/// file (a flipped byte in compressed data decodes to 2e64 deg): the load fails with an error
/// naming the file, trial, channel, stride, value and bound. The ranges are wide on purpose:
/// joint angles of gait and sit-stand stay within about [-40, 130] deg, walking and sit-stand
/// joint moments within about 3 N*m/kg, vertical ground reaction force within 1.5 BW (Winter,
/// Biomechanics and Motor Control of Human Movement, 4th ed., 2009), so these bounds flag only
/// what is impossible, never an unusual person. Documented in docs/data-formats.md.
struct PlausibilityLimits {
  double angle_abs_max_deg = 180.0;            ///< every joint and segment angle
  double moment_abs_max_Nm_per_kg = 10.0;      ///< every joint moment
  double vertical_grf_min_bw = -0.5;           ///< force-plate offset and noise below zero
  double vertical_grf_max_bw = 5.0;            ///< running peaks stay under 3 BW
  double mass_min_kg = 20.0;                   ///< the body mass of every subject
  double mass_max_kg = 300.0;
};

struct LoadSettings {
  MatSignConvention mat_sign_convention = MatSignConvention::kAsStored;
  NonFiniteStrides non_finite_strides = NonFiniteStrides::kError;
  /// Body masses by subject id, used when a .mat file carries no ParticipantDetails body mass.
  std::map<std::string, double> subject_mass_kg;
  /// Used (with a note) when neither the file nor subject_mass_kg gives a subject's mass. About
  /// the mean of adult gait-lab cohorts; it scales only the force plates' body-weight units.
  double default_mass_kg = 75.0;
  /// Duration assumed for a sit-stand motion when the file has none: the middle of the
  /// 1.5–3 s range of healthy adults (Schenkman et al. 1990; the synthetic population uses it).
  double sit_stand_duration_s = 2.0;
  /// Standard gravity, to convert force-plate newtons to body weights.
  double gravity_mps2 = 9.80665;
  PlausibilityLimits plausibility;
};

/// Throws Error naming the field if a mass, duration or gravity is not positive and finite, or a
/// plausibility range is empty or not finite.
void validate(const LoadSettings& settings);

std::string_view to_string(MatSignConvention convention);
/// "as-stored", "negate-knee-angle-moment", "negate-hip-knee-moments"; nullopt otherwise.
std::optional<MatSignConvention> parse_mat_sign_convention(std::string_view text);

}  // namespace legtune::data
