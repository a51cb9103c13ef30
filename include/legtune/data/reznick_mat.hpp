#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "legtune/core/atomic_file.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/data/load_settings.hpp"

// The Reznick et al. 2021 (Scientific Data 8:184) Normalized.mat layout, read and written through
// matio, in MATLAB v7.3 (HDF5) and v5:
//   Normalized.<ABxx>.Walk.<speed>.<incline>.{jointAngles, jointMoments, forceplates}
//   Normalized.<ABxx>.SitStand.{sitToStand, standToSit}.{jointAngles, jointMoments, forceplates}
//   Normalized.<ABxx>.ParticipantDetails   (optional cell array {name, value, unit}: 'Bodymass' kg)
// with arrays [150 phase points × 3 planes × strides] (plane 1 sagittal; angles deg, moments
// N·m/kg, forces N with the vertical in column 2, stored downward-negative). The SitStand mode is
// legtune's documented layout for sit-stand trials; the loader reads it when present. Every
// loader decision (signs, masses, thigh angle, durations) is in docs/data-formats.md.

namespace legtune::data {

/// 8 GiB: a ceiling far above a gait data set of this layout, below what fills a disk or memory.
inline constexpr FileKind kMatFileKind{"gait data MAT file", std::size_t{8} << 30};

enum class MatVersion { kV5, kV73 };

/// Reads a Normalized.mat file. Throws Error naming the file, the field path and what was
/// expected for anything it cannot take (not a MAT file, no Normalized struct, wrong shape, ...).
Dataset read_reznick_mat(const std::filesystem::path& path, const LoadSettings& settings = {});

/// Writes the data set in the same layout (e.g. for MATLAB users), atomically: the target is
/// either untouched or complete. `signs` is the convention the file should carry (the same
/// negation the reader undoes); the vertical force is written in N, downward-negative, from the
/// subject's mass; the thigh angle is written as PelvisAngles = hip − thigh.
void write_reznick_mat(const Dataset& data, const std::filesystem::path& path, MatVersion version,
                       MatSignConvention signs = MatSignConvention::kAsStored,
                       double gravity_mps2 = LoadSettings{}.gravity_mps2);

/// "s0x8" → 0.8, "s1" → 1.0, "s1x2" → 1.2 (m/s); nullopt for anything else (e.g. "a0x2").
std::optional<double> parse_speed_key(std::string_view key);
/// "in10" → −10, "in5" → −5, "i0" → 0, "i5" → 5, "i10" → 10 (deg); nullopt otherwise.
std::optional<double> parse_incline_key(std::string_view key);
std::string speed_key(double speed_mps);
std::string incline_key(double incline_deg);

}  // namespace legtune::data
