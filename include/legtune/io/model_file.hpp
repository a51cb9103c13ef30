#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/clock.hpp"
#include "legtune/core/gait_model.hpp"
#include "legtune/core/hash.hpp"

// The controller model file: versioned JSON that holds everything needed to evaluate the
// controller (no dataset), the settings and profile it was made with, the fit summary and its
// creation time, protected by a checksum.
//
//   {"format": "legtune-model", "version": 2, "created_utc": "...", "model": {...},
//    "settings": {...}, "profile": {...} | null, "fit_summary": {...}, "dataset": "...",
//    "checksum_fnv1a64": "<16 hex digits>"}
//
// The checksum is FNV-1a 64 of the canonical dump (nlohmann::json::dump(), keys sorted, no
// whitespace) of the whole object without the "checksum_fnv1a64" member. Format in
// docs/fitting.md, "Model file".

namespace legtune::io {

inline constexpr std::string_view kModelFormat = "legtune-model";
/// Version 2 added "model.activities" {"walking", "sit_stand"} and writes only the pieces of the
/// activities held; version 1 files (no flags, every piece) are read as holding both.
inline constexpr int kModelFormatVersion = 2;
/// A model file is about 150 kB (pretty-printed, with its fit summary); 64 MiB is generous.
inline constexpr FileKind kModelFileKind{"model file", std::size_t{64} << 20};
/// The basis the stance coefficients are in, named in the file.
inline constexpr std::string_view kStanceBasis = "shifted_legendre_on_stance_fraction";
inline constexpr std::string_view kSwingBasis = "fourier_degree_10_times_bernstein_speed_incline";
inline constexpr std::string_view kSitStandBasis = "shifted_legendre_on_sit_stand_phase";

struct ModelFile {
  GaitModel model;
  nlohmann::json settings = nlohmann::json::object();
  nlohmann::json profile = nullptr;  ///< the profile file's JSON as given (opaque for now)
  nlohmann::json fit_summary = nlohmann::json::object();
  std::string dataset;      ///< where the training data came from
  std::string created_utc;  ///< ISO 8601, e.g. 2026-12-12T08:00:00Z
};

nlohmann::json to_json(const GaitModel& model);
/// Throws Error naming the field on a missing or malformed member, and validates the model (the
/// one validator, core/model_check.hpp): `source` names the file in messages.
GaitModel gait_model_from_json(const nlohmann::json& j, std::string_view source = "model file");

/// FNV-1a 64 of a byte string (core/hash.hpp; the file's checksum).
using legtune::fnv1a64;

/// The file text (pretty-printed JSON with its checksum).
std::string model_file_text(const ModelFile& file);
/// Parses and verifies: format, version (a future version is an error), checksum, content.
/// `where` names the source in messages.
ModelFile parse_model_file(std::string_view text, std::string_view where);

/// Writes atomically (never a partial file).
void save_model_file(const std::filesystem::path& path, const ModelFile& file);
ModelFile load_model_file(const std::filesystem::path& path);

/// Now, as ISO 8601 UTC (core/clock.hpp; the model file's and the records' created_utc).
using legtune::utc_now_iso8601;

}  // namespace legtune::io
