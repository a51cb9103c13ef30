#include "legtune/data/sign_check.hpp"

#include <cmath>

#include "legtune/core/phase.hpp"

namespace legtune::data {
namespace {

/// The signed value of largest magnitude of a curve over phases [from, to).
double dominant_extreme(const Curve& c, double from, double to) {
  double best = 0.0;
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    const double s = phase_at(k);
    const double v = c[static_cast<Eigen::Index>(k)];
    if (s >= from && s < to && std::abs(v) > std::abs(best)) best = v;
  }
  return best;
}

std::string finding(std::size_t count, std::size_t of, const std::string& what) {
  return "sign check: " + std::to_string(count) + " of " + std::to_string(of) + " walking trials " +
         what;
}

}  // namespace

SignCheck check_signs(const Dataset& data) {
  SignCheck out;
  for (const Trial& t : data.trials()) {
    if (t.task.activity != Activity::kWalk) continue;
    ++out.walking_trials;
    if (t.has(Channel::kKneeAngle) &&
        dominant_extreme(mean_of_strides(t.channel(Channel::kKneeAngle)), 0.5, 1.0) < 0.0) {
      ++out.knee_angle_flipped;
    }
    if (t.has(Channel::kAnkleMoment)) {
      const Curve ankle = mean_of_strides(t.channel(Channel::kAnkleMoment));
      if (dominant_extreme(ankle, 0.3, 0.7) > 0.0) ++out.ankle_moment_flipped;
      if (ankle.cwiseAbs().maxCoeff() > 20.0) ++out.moment_scale_implausible;
    }
    if (t.has(Channel::kKneeMoment) &&
        dominant_extreme(mean_of_strides(t.channel(Channel::kKneeMoment)), 0.05, 0.25) > 0.0) {
      ++out.knee_moment_flipped;
    }
  }
  return out;
}

std::vector<std::string> sign_check_notes(const SignCheck& c) {
  std::vector<std::string> notes;
  const std::size_t n = c.walking_trials;
  if (c.knee_angle_flipped > 0) {
    notes.push_back(finding(c.knee_angle_flipped, n,
                            "look flipped: peak swing knee flexion is negative (expected "
                            "flexion +; try another sign convention)"));
  }
  if (c.ankle_moment_flipped > 0) {
    notes.push_back(finding(c.ankle_moment_flipped, n,
                            "look flipped: the ankle push-off moment is positive (expected "
                            "plantarflexor moments negative)"));
  }
  if (c.knee_moment_flipped > 0) {
    notes.push_back(finding(c.knee_moment_flipped, n,
                            "look flipped: the loading-response knee moment is flexor (expected a "
                            "negative, extensor moment)"));
  }
  if (c.moment_scale_implausible > 0) {
    notes.push_back(finding(c.moment_scale_implausible, n,
                            "have ankle moments above 20 N*m/kg: the file's moment unit is "
                            "probably not N*m/kg"));
  }
  return notes;
}

}  // namespace legtune::data
