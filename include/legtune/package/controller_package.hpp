#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "legtune/control/controller_model.hpp"
#include "legtune/core/atomic_file.hpp"

// The leg's controller package: a directory holding
//   model.bin       the compact binary model (control/model_binary.hpp), what the leg loads;
//   manifest.json   what is in it: model checksum and size, profile, creation time, trained
//                   ranges, device limits, the user's mass (units in every key);
//   legtune_model.c (optional) the same bytes baked into a C source for firmware builds.
// Everything is validated and encoded in memory first; a package that fails validation is never
// written. The package is written as a new hidden directory that replaces the old one in one
// rename, so a reader sees the old package or the new one, never parts of both. Readers (`legtune
// controller check`, `replay`, the leg's library) check that every promise of the manifest about
// the model (checksum, size, mass, device limits, ranges, grid) is what model.bin holds.

namespace legtune::package {

inline constexpr const char* kPackageModelFile = "model.bin";
inline constexpr const char* kPackageManifestFile = "manifest.json";
inline constexpr const char* kPackageCSourceFile = "legtune_model.c";
inline constexpr const char* kPackageFormat = "legtune-controller-package";

struct PackageInfo {
  std::string profile = "normative";  ///< the clinical tuning profile the model was made with
  std::string source_model;           ///< the model file it was exported from, if any
  std::string created_utc;            ///< ISO 8601; empty: now
};

struct PackageSummary {
  std::filesystem::path dir;
  std::uint32_t model_crc32 = 0;
  std::size_t model_bytes = 0;
  nlohmann::json manifest;
};

/// Validates, encodes and writes the package into `dir` (created if missing). Throws legtune::Error
/// naming the field, value and bound if the model is invalid (nothing is written then).
PackageSummary write_controller_package(const std::filesystem::path& dir,
                                        const control::ControllerModel& model,
                                        const PackageInfo& info, bool with_c_source);

struct LoadedPackage {
  std::unique_ptr<control::ControllerModel> model;  ///< ~35 kB: on the heap
  PackageSummary summary;
};

inline constexpr FileKind kPackageManifestFileKind{"package manifest", std::size_t{1} << 20};

/// The bytes of a package's model file and (when present, or when required) its manifest, read
/// as one: through one handle on the directory (DirectoryHandle), opened again (at most 5 times)
/// when an export replaced the directory between the two reads, so the two always come from the
/// same export. Throws Error naming the file that cannot be read.
struct PackageFiles {
  std::string model;
  std::optional<std::string> manifest;
};
PackageFiles read_package_files(const std::filesystem::path& dir,
                                std::string_view model_name = kPackageModelFile,
                                bool manifest_required = true);

/// Reads and checks a package (read_package_files): the model decodes (header, CRC, structure,
/// validation) and the manifest agrees with it (verify_package_manifest). Throws legtune::Error
/// saying what is wrong.
LoadedPackage read_controller_package(const std::filesystem::path& dir);

/// Throws legtune::Error naming `where`, the field, the manifest's value and model.bin's unless
/// every model-derived field of `manifest` is what package_manifest() writes for `model` (numbers
/// equal and of the same kind: a byte count must be an integer), and profile, source_model and
/// created_utc are strings.
void verify_package_manifest(const nlohmann::json& manifest, const control::ControllerModel& model,
                             std::uint32_t model_crc32, std::size_t model_bytes,
                             const std::string& where);

nlohmann::json package_manifest(const control::ControllerModel& model, const PackageInfo& info,
                                std::uint32_t model_crc32, std::size_t model_bytes,
                                bool with_c_source);

/// A C source defining `legtune_model[]`, `legtune_model_size` and `legtune_model_crc32`.
std::string package_c_source(const std::vector<std::uint8_t>& model_bytes, const PackageInfo& info);

/// Human-readable description of a package (for `legtune controller check`).
std::string describe_package(const LoadedPackage& package);

/// "0xCBF43926".
std::string crc32_hex(std::uint32_t crc);

}  // namespace legtune::package
