#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "legtune/core/atomic_file.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/data/load_settings.hpp"

// The long-format CSV of gait data: one row per phase sample, header exactly kCsvHeader, angles in
// degrees and moments in N·m/kg at the file edge (radians inside). The format and every reader
// decision are in docs/data-formats.md. The reader is strict: any row it cannot take as written is
// an Error naming the file, the line, the column and what was expected.

namespace legtune::data {

/// The long-format CSV of the whole synthetic population (10 subjects, 17 tasks, ~30 strides) is
/// 155 MB; 1 GiB leaves room for larger studies.
inline constexpr FileKind kCsvFileKind{"gait data CSV file", std::size_t{1} << 30};

inline constexpr std::array<std::string_view, 16> kCsvColumns = {"subject",
                                                                 "mass_kg",
                                                                 "activity",
                                                                 "speed_mps",
                                                                 "incline_deg",
                                                                 "stride",
                                                                 "stride_duration_s",
                                                                 "phase",
                                                                 "hip_angle_deg",
                                                                 "knee_angle_deg",
                                                                 "ankle_angle_deg",
                                                                 "thigh_angle_deg",
                                                                 "hip_moment_Nm_kg",
                                                                 "knee_moment_Nm_kg",
                                                                 "ankle_moment_Nm_kg",
                                                                 "vertical_grf_bw"};

/// kCsvColumns joined by commas.
std::string csv_header();
/// The CSV column of a channel ("knee_angle_deg", ...).
std::string_view csv_column(Channel channel);

/// Minimum samples per stride in a CSV file.
inline constexpr std::size_t kMinCsvSamplesPerStride = 20;

/// Reads a CSV file. Strides off the phase grid are resampled (resample.hpp); missing stride
/// durations and toe-offs are estimated, with notes.
Dataset read_csv(const std::filesystem::path& path, const LoadSettings& settings = {});
/// The same from text already in memory; `name` stands for the file in messages.
Dataset parse_csv(std::string_view text, std::string_view name, const LoadSettings& settings = {});

/// The CSV text of a data set (grid phases, every stride's duration, missing channels empty).
std::string to_csv(const Dataset& data);
/// Writes to_csv(data) atomically: the target is either untouched or complete.
void write_csv(const Dataset& data, const std::filesystem::path& path);

}  // namespace legtune::data
