#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "legtune/data/dataset.hpp"

// Checks that loaded walking data follow legtune's signs (hip, knee flexion +, ankle dorsiflexion +; internal moments positive along the angle) and units, on each trial's stride mean.
// Files from other tools differ in sign convention (see MatSignConvention); a flipped channel
// looks plausible curve by curve, so the loaders run these checks and put a note in the Dataset.

namespace legtune::data {

struct SignCheck {
  std::size_t walking_trials = 0;
  /// Swing (s ≥ 0.5): the knee's largest excursion is extension, i.e. peak swing flexion negative.
  std::size_t knee_angle_flipped = 0;
  /// Push-off (0.3 ≤ s < 0.7): the ankle's largest moment is positive (dorsiflexor).
  std::size_t ankle_moment_flipped = 0;
  /// Loading response (0.05 ≤ s < 0.25): the knee's largest moment is positive (flexor), where an
  /// extensor (negative) moment supports the body.
  std::size_t knee_moment_flipped = 0;
  /// Peak |ankle moment| above 20 N·m/kg: more than ten times any human's, e.g. N·mm/kg.
  std::size_t moment_scale_implausible = 0;
};

SignCheck check_signs(const Dataset& data);
/// One note per finding (none if the data look right).
std::vector<std::string> sign_check_notes(const SignCheck& check);

}  // namespace legtune::data
