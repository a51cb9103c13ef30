#pragma once
#include <cstdint>
#include <string_view>

// Checksums of byte strings (the model file's, the server's ETags).

namespace legtune {

/// FNV-1a 64 of a byte string.
std::uint64_t fnv1a64(std::string_view bytes);

}  // namespace legtune
