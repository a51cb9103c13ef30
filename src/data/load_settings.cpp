#include "legtune/data/load_settings.hpp"

#include <array>
#include <string>
#include <utility>

#include "legtune/core/error.hpp"

namespace legtune::data {
namespace {

constexpr std::array<std::pair<MatSignConvention, std::string_view>, 3> kConventionNames = {{
    {MatSignConvention::kAsStored, "as-stored"},
    {MatSignConvention::kNegateKneeAngleAndMoment, "negate-knee-angle-moment"},
    {MatSignConvention::kNegateHipAndKneeMoments, "negate-hip-knee-moments"},
}};

void check_positive(std::string_view field, double value, double hi) {
  if (!(value > 0.0 && value <= hi)) throw_out_of_bounds("load settings", field, value, 0.0, hi);
}

}  // namespace

void validate(const LoadSettings& s) {
  check_positive("default_mass_kg", s.default_mass_kg, 500.0);
  check_positive("sit_stand_duration_s", s.sit_stand_duration_s, 60.0);
  check_positive("gravity_mps2", s.gravity_mps2, 100.0);
  for (const auto& [id, mass] : s.subject_mass_kg) {
    check_positive("subject_mass_kg[" + id + "]", mass, 500.0);
  }
  const PlausibilityLimits& p = s.plausibility;
  check_positive("plausibility.angle_abs_max_deg", p.angle_abs_max_deg, 1e6);
  check_positive("plausibility.moment_abs_max_Nm_per_kg", p.moment_abs_max_Nm_per_kg, 1e6);
  check_positive("plausibility.vertical_grf_max_bw", p.vertical_grf_max_bw, 1e6);
  if (!(p.vertical_grf_min_bw < p.vertical_grf_max_bw && p.vertical_grf_min_bw > -1e6)) {
    throw_out_of_bounds("load settings", "plausibility.vertical_grf_min_bw", p.vertical_grf_min_bw,
                        -1e6, p.vertical_grf_max_bw);
  }
  check_positive("plausibility.mass_max_kg", p.mass_max_kg, 1e6);
  if (!(p.mass_min_kg > 0.0 && p.mass_min_kg < p.mass_max_kg)) {
    throw_out_of_bounds("load settings", "plausibility.mass_min_kg", p.mass_min_kg, 0.0,
                        p.mass_max_kg);
  }
}

std::string_view to_string(MatSignConvention convention) {
  for (const auto& [c, name] : kConventionNames) {
    if (c == convention) return name;
  }
  return "?";
}

std::optional<MatSignConvention> parse_mat_sign_convention(std::string_view text) {
  for (const auto& [c, name] : kConventionNames) {
    if (name == text) return c;
  }
  return std::nullopt;
}

}  // namespace legtune::data
