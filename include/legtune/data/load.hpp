#pragma once
#include <string_view>

#include "legtune/data/dataset.hpp"
#include "legtune/data/load_settings.hpp"

namespace legtune::data {

/// Opens a data set by the name a user gives on the command line: "synthetic" (or empty) for the
/// embedded synthetic population, "synthetic:SEED" for another seed, otherwise a file path whose
/// extension selects the loader: .mat → read_reznick_mat, .csv → read_csv (case-insensitive).
/// Throws Error naming the path on any failure.
Dataset load_dataset(std::string_view spec, const LoadSettings& settings);
Dataset load_dataset(std::string_view spec);

}  // namespace legtune::data
