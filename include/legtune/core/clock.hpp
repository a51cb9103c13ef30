#pragma once
#include <string>

// Wall-clock time for records and files (never for control: the controller counts its own ticks).

namespace legtune {

/// Now, as ISO 8601 UTC ("2026-12-14T09:30:00Z").
std::string utc_now_iso8601();

}  // namespace legtune
