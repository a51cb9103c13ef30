#include "legtune/data/load.hpp"

#include <cctype>
#include <charconv>
#include <filesystem>
#include <string>

#include "legtune/core/error.hpp"
#include "legtune/data/csv_format.hpp"
#include "legtune/data/reznick_mat.hpp"
#include "legtune/data/synthetic.hpp"

namespace legtune::data {
namespace {

constexpr std::string_view kSyntheticPrefix = "synthetic:";

Dataset load_synthetic_spec(std::string_view spec) {
  SyntheticSettings settings;
  if (spec.starts_with(kSyntheticPrefix)) {
    const auto digits = spec.substr(kSyntheticPrefix.size());
    const auto [end, ec] =
        std::from_chars(digits.data(), digits.data() + digits.size(), settings.seed);
    if (ec != std::errc{} || end != digits.data() + digits.size()) {
      throw_unexpected("--data", "synthetic seed", "a non-negative integer", std::string(digits));
    }
  }
  return generate_synthetic_population(settings);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

Dataset load_dataset(std::string_view spec, const LoadSettings& settings) {
  if (spec.empty() || spec == "synthetic" || spec.starts_with(kSyntheticPrefix)) {
    return load_synthetic_spec(spec);
  }
  const std::filesystem::path path{std::string(spec)};
  if (!std::filesystem::exists(path)) throw Error(path.string() + ": no such file");
  const std::string ext = lower(path.extension().string());
  if (ext == ".mat") return read_reznick_mat(path, settings);
  if (ext == ".csv") return read_csv(path, settings);
  throw_unexpected(path.string(), "extension", ".mat (Reznick 2021 Normalized.mat) or .csv",
                   ext.empty() ? "none" : ext);
}

Dataset load_dataset(std::string_view spec) {
  return load_dataset(spec, LoadSettings{});
}

}  // namespace legtune::data
