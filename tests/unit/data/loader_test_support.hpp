#pragma once
// Shared by the data loader tests: a scratch folder per test, small synthetic populations, CSV text
// surgery, and error-message checks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "legtune/core/error.hpp"
#include "support/error_of.hpp"  // expect_error
#include "legtune/data/synthetic.hpp"

namespace legtune::test {

/// A fresh folder under the system temp dir, removed when the test ends.
class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("legtune_loader_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" +
            info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  std::filesystem::path dir_;
};

/// A reduced synthetic population: all 15 walking tasks and both sit-stand activities, but few
/// subjects and strides, so the tests stay fast.
inline data::Dataset small_population(int subjects = 2, int strides = 3) {
  data::SyntheticSettings s;
  s.subject_count = subjects;
  s.strides_per_walking_task = strides;
  s.repetitions_per_sit_stand = 2;
  return data::generate_synthetic_population(s);
}

/// One subject, one walking task (1.0 m/s level) with 2–4 strides, both sit-stand activities.
inline data::Dataset tiny_population() {
  data::SyntheticSettings s;
  s.subject_count = 1;
  s.strides_per_walking_task = 2;
  s.repetitions_per_sit_stand = 2;
  s.speeds_mps = {1.0};
  s.inclines_deg = {0.0};
  return data::generate_synthetic_population(s);
}

inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  return lines;
}

inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

inline std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

inline std::string join_fields(const std::vector<std::string>& f) {
  std::string out;
  for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
  return out;
}

/// The CSV text with field `column` of (1-based) file line `line` replaced.
inline std::string with_field(const std::string& text, std::size_t line, std::size_t column,
                              const std::string& value) {
  auto lines = split_lines(text);
  auto f = split_fields(lines.at(line - 1));
  f.at(column) = value;
  lines[line - 1] = join_fields(f);
  return join_lines(lines);
}

inline std::string field_of(const std::string& text, std::size_t line, std::size_t column) {
  return split_fields(split_lines(text).at(line - 1)).at(column);
}

}  // namespace legtune::test
