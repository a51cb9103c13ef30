#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "legtune/core/task.hpp"

// The recorded channels of a stride. Inside the library: angles in rad, moments in N·m/kg
// (internal joint moments, positive in the direction of the positive angle), vertical ground
// reaction force in body weights. Signs: hip flexion +, knee flexion +, ankle
// dorsiflexion +, global thigh angle flexion + from vertical.

namespace legtune::data {

enum class Channel {
  kHipAngle,
  kKneeAngle,
  kAnkleAngle,
  kThighAngle,
  kHipMoment,
  kKneeMoment,
  kAnkleMoment,
  kVerticalGrf,
};

inline constexpr std::size_t kChannelCount = 8;
inline constexpr std::array<Channel, kChannelCount> kAllChannels = {
    Channel::kHipAngle,   Channel::kKneeAngle,   Channel::kAnkleAngle,  Channel::kThighAngle,
    Channel::kHipMoment,  Channel::kKneeMoment,  Channel::kAnkleMoment, Channel::kVerticalGrf};

constexpr std::size_t index_of(Channel c) { return static_cast<std::size_t>(c); }

/// "hip_angle", "knee_moment", "vertical_grf", ...
std::string_view to_string(Channel channel);
std::optional<Channel> parse_channel(std::string_view text);
/// SI unit inside the library: "rad", "N*m/kg", "BW".
std::string_view si_unit(Channel channel);
bool is_angle(Channel channel);
bool is_moment(Channel channel);

Channel angle_channel(Joint joint);
Channel moment_channel(Joint joint);

}  // namespace legtune::data
