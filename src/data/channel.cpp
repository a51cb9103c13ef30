#include "legtune/data/channel.hpp"

namespace legtune::data {

std::string_view to_string(Channel channel) {
  switch (channel) {
    case Channel::kHipAngle: return "hip_angle";
    case Channel::kKneeAngle: return "knee_angle";
    case Channel::kAnkleAngle: return "ankle_angle";
    case Channel::kThighAngle: return "thigh_angle";
    case Channel::kHipMoment: return "hip_moment";
    case Channel::kKneeMoment: return "knee_moment";
    case Channel::kAnkleMoment: return "ankle_moment";
    case Channel::kVerticalGrf: return "vertical_grf";
  }
  return "?";
}

std::optional<Channel> parse_channel(std::string_view text) {
  for (Channel c : kAllChannels) {
    if (to_string(c) == text) return c;
  }
  return std::nullopt;
}

bool is_angle(Channel channel) { return index_of(channel) <= index_of(Channel::kThighAngle); }
bool is_moment(Channel channel) {
  return channel == Channel::kHipMoment || channel == Channel::kKneeMoment ||
         channel == Channel::kAnkleMoment;
}

std::string_view si_unit(Channel channel) {
  if (is_angle(channel)) return "rad";
  if (is_moment(channel)) return "N*m/kg";
  return "BW";
}

Channel angle_channel(Joint joint) {
  switch (joint) {
    case Joint::kHip: return Channel::kHipAngle;
    case Joint::kKnee: return Channel::kKneeAngle;
    case Joint::kAnkle: return Channel::kAnkleAngle;
  }
  return Channel::kKneeAngle;
}

Channel moment_channel(Joint joint) {
  switch (joint) {
    case Joint::kHip: return Channel::kHipMoment;
    case Joint::kKnee: return Channel::kKneeMoment;
    case Joint::kAnkle: return Channel::kAnkleMoment;
  }
  return Channel::kKneeMoment;
}

}  // namespace legtune::data
