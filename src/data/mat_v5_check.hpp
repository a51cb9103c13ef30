#pragma once
#include <cstdint>
#include <filesystem>

// A structural check of a MAT v5 file before matio reads it. matio trusts the sizes a file
// declares: a damaged struct header declaring 10^9 elements makes it allocate (and loop) for all
// of them, a truncated file loads its first variables silently. This walks every top-level data
// element, inflating the compressed ones as a stream (nothing is kept), and checks that
//   - every element and sub-element fits inside the one that holds it, and the file is complete;
//   - every array's declared element count is backed by bytes that are really there: a numeric or
//     char array's data holds exactly dims-product values, a struct or cell array is followed by
//     at least one 8-byte tag per element (and field);
//   - the inflated bytes, and so what matio will allocate for them, stay within `max_bytes`.
// Errors name the file, the variable path (Normalized.AB01.Walk), what was declared and what the
// file holds.

namespace legtune::data {

/// Before matio opens a file: its 128-byte header must be a v5 or v7.3 one (version 0x0100 or
/// 0x0200, endian mark "IM" or "MI" at bytes 124-127). matio tries any other file as MAT v4,
/// whose 20-byte header it trusts: a name length of 1.4 GB in a 675-byte file made it calloc
/// 1.4 GB and clear it (fuzz_mat). legtune reads v5 and v7.3 only.
void check_mat_header(const std::filesystem::path& path);

void check_mat_v5_structure(const std::filesystem::path& path, std::uint64_t max_bytes);

}  // namespace legtune::data
