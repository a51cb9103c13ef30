#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/channel.hpp"
#include "legtune/data/csv_format.hpp"

// The CSV format as docs/data-formats.md documents it, read from the document itself, and every
// channel's unit and classification checked against a table written here (not against the code's
// own helpers, which a round trip would use on both sides).

namespace legtune::data {
namespace {

std::string documented_header() {
  std::ifstream in(std::string(LEGTUNE_SOURCE_DIR) + "/docs/data-formats.md");
  EXPECT_TRUE(in.good()) << "docs/data-formats.md not found";
  std::string line;
  bool after_marker = false, in_block = false;
  while (std::getline(in, line)) {
    if (line.find("header exactly:") != std::string::npos) after_marker = true;
    if (after_marker && line.rfind("```", 0) == 0) {
      if (in_block) break;
      in_block = true;
      continue;
    }
    if (in_block) return line;
  }
  return "";
}

TEST(CsvDocumented, HeaderIsTheTextInDataFormatsMd) {
  const std::string doc = documented_header();
  ASSERT_FALSE(doc.empty()) << "no header block after 'header exactly:' in docs/data-formats.md";
  EXPECT_EQ(csv_header(), doc);
}

struct ChannelFacts {
  Channel channel;
  const char* name;
  const char* column;
  const char* si_unit;
  bool angle, moment;
};

// The data model in docs/data-formats.md: angles in rad (degrees in the file), moments in
// N·m/kg, vertical ground reaction force in body weights.
constexpr std::array<ChannelFacts, kChannelCount> kFacts = {{
    {Channel::kHipAngle, "hip_angle", "hip_angle_deg", "rad", true, false},
    {Channel::kKneeAngle, "knee_angle", "knee_angle_deg", "rad", true, false},
    {Channel::kAnkleAngle, "ankle_angle", "ankle_angle_deg", "rad", true, false},
    {Channel::kThighAngle, "thigh_angle", "thigh_angle_deg", "rad", true, false},
    {Channel::kHipMoment, "hip_moment", "hip_moment_Nm_kg", "N*m/kg", false, true},
    {Channel::kKneeMoment, "knee_moment", "knee_moment_Nm_kg", "N*m/kg", false, true},
    {Channel::kAnkleMoment, "ankle_moment", "ankle_moment_Nm_kg", "N*m/kg", false, true},
    {Channel::kVerticalGrf, "vertical_grf", "vertical_grf_bw", "BW", false, false},
}};

TEST(CsvDocumented, EveryChannelHasItsColumnUnitAndClass) {
  for (const ChannelFacts& f : kFacts) {
    SCOPED_TRACE(f.name);
    EXPECT_EQ(to_string(f.channel), f.name);
    EXPECT_EQ(parse_channel(f.name), f.channel);
    EXPECT_EQ(csv_column(f.channel), f.column);
    EXPECT_EQ(si_unit(f.channel), f.si_unit);
    EXPECT_EQ(is_angle(f.channel), f.angle);
    EXPECT_EQ(is_moment(f.channel), f.moment);
    EXPECT_NE(documented_header().find(f.column), std::string::npos);
  }
}

/// One level-walking stride of 150 grid rows; each channel constant at its `file_values` entry
/// except the force, which drops to zero at 60 % (toe-off).
std::string one_stride_csv(const std::array<double, kChannelCount>& file_values) {
  std::ostringstream out;
  out << csv_header() << "\n";
  for (int k = 0; k < 150; ++k) {
    out << "AB01,72.5,walk,1.0,0,0,1.1," << format_number(k / 150.0);
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      const double v = kAllChannels[c] == Channel::kVerticalGrf && k >= 90 ? 0.0 : file_values[c];
      out << "," << format_number(v);
    }
    out << "\n";
  }
  return out.str();
}

TEST(CsvDocumented, EveryChannelIsConvertedAtTheFileEdgeAndOnlyAngles) {
  // Degrees for the four angles, N·m/kg and body weights unchanged.
  const std::array<double, kChannelCount> file = {12.5, 35.0, -7.5, 30.0, 0.625, -0.375, -1.25, 1.0};
  const Dataset d = parse_csv(one_stride_csv(file), "by-hand.csv");
  ASSERT_EQ(d.trials().size(), 1u);
  const Trial& t = d.trials().front();
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const ChannelFacts& f = kFacts[c];
    ASSERT_EQ(f.channel, kAllChannels[c]);
    SCOPED_TRACE(f.name);
    const double inside = t.channel(f.channel)(10, 0);
    if (f.angle) {
      EXPECT_NEAR(inside, file[c] * kPi / 180.0, 1e-15);
    } else {
      EXPECT_EQ(inside, file[c]);
    }
  }
  // Written back, the file holds degrees again under the *_deg columns.
  const std::string text = to_csv(d);
  std::istringstream lines(text);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  std::vector<std::string> fields;
  std::stringstream ss(row);
  for (std::string field; std::getline(ss, field, ',');) fields.push_back(field);
  ASSERT_EQ(fields.size(), 16u);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    EXPECT_NEAR(std::stod(fields[8 + c]), file[c], 1e-12) << kFacts[c].column;
  }
}

}  // namespace
}  // namespace legtune::data
