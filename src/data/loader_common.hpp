#pragma once
// Private to the file loaders (csv_format.cpp, reznick_mat.cpp): the estimates both use where a
// file lacks a quantity, and the notes that say so.
#include <cstddef>
#include <string>
#include <vector>

#include "legtune/data/dataset.hpp"
#include "legtune/data/load_settings.hpp"

namespace legtune::data::detail {

/// Stride (or motion) duration used when the file has none.
double estimated_duration_s(const Task& task, const LoadSettings& settings);

struct ToeOffTally {
  std::size_t detected = 0;             ///< strides whose toe-off came from vertical_grf
  std::size_t estimated_no_force = 0;   ///< strides of trials without vertical_grf
  std::size_t estimated_not_found = 0;  ///< strides whose force never fell below the threshold
};

/// Sets trial.toe_off_phase: NaN for sit-stand; detect_toe_off on vertical_grf where the trial has
/// it; estimated_toe_off_phase(speed) otherwise. Counts what it did.
void fill_toe_off(Trial& trial, ToeOffTally& tally);

std::vector<std::string> toe_off_notes(const ToeOffTally& tally);
/// Throws Error naming the file (data.source()), the subject and task, the channel, the stride
/// and phase point, the value (in file units) and the bound of settings.plausibility, for the
/// first sample or subject mass outside the plausible ranges.
void check_plausible(const Dataset& data, const LoadSettings& settings);

/// Note for `count` strides whose duration was estimated ("" if none).
std::string duration_note(std::size_t count, std::string_view why, const LoadSettings& settings);

}  // namespace legtune::data::detail
