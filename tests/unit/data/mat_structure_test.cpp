// A damaged MAT v5 file is refused before matio reads it, when what it declares (an element
// count, a byte count) is not backed by bytes in the file: matio would otherwise allocate for the
// declared count (10^8 struct elements, 2*10^8 doubles) and loop over it.
#include <gtest/gtest.h>
#include <matio.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/data/reznick_mat.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"
#include "unit/data/loader_test_support.hpp"

namespace legtune::data {
namespace {

using test::TempDir;

// An uncompressed v5 file with one top-level array written by matio: a 1x1 struct Normalized
// {AB01: 2x2 double}, or the 2x2 double alone.
std::string written_v5(const std::filesystem::path& file, bool as_struct) {
  double values[4] = {1, 2, 3, 4};
  size_t dims[2] = {2, 2};
  matvar_t* x = Mat_VarCreate(as_struct ? "AB01" : "Normalized", MAT_C_DOUBLE, MAT_T_DOUBLE, 2,
                              dims, values, 0);
  matvar_t* var = x;
  if (as_struct) {
    size_t one[2] = {1, 1};
    const char* fields[] = {"AB01"};
    var = Mat_VarCreateStruct("Normalized", 2, one, fields, 1);
    Mat_VarSetStructFieldByName(var, "AB01", 0, x);
  }
  mat_t* mat = Mat_CreateVer(file.c_str(), nullptr, MAT_FT_MAT5);
  EXPECT_NE(mat, nullptr);
  EXPECT_EQ(Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(var);
  Mat_Close(mat);
  return read_file(file);
}

std::uint32_t u32_at(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // the file is little-endian, as is this machine
  return v;
}

void set_u32(std::string& b, std::size_t at, std::uint32_t v) {
  std::memcpy(b.data() + at, &v, 4);
}

// The top-level array's dimensions: its tag at byte 128, the array flags element (16 bytes)
// at 136, then the dimensions element {miINT32 = 5, 8 bytes} at 152 with dims[1] at 164.
constexpr std::size_t kDimsTag = 152;
constexpr std::size_t kSecondDim = 164;

void refused_quickly(const std::filesystem::path& file, std::initializer_list<std::string_view> parts) {
  const auto start = std::chrono::steady_clock::now();
  test::expect_error([&] { (void)read_reznick_mat(file); }, parts);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(MatStructure, StructElementCountBeyondTheFileIsRefused) {
  TempDir dir;
  const auto file = dir / "Normalized.mat";
  std::string bytes = written_v5(file, true);
  ASSERT_EQ(u32_at(bytes, kDimsTag), 5u);
  ASSERT_EQ(u32_at(bytes, kDimsTag + 4), 8u);
  ASSERT_EQ(u32_at(bytes, kSecondDim), 1u);
  // As written, the file is not refused as damaged (it lacks the Reznick layout's subjects).
  EXPECT_EQ(test::error_of([&] { (void)read_reznick_mat(file); }).find("damaged"),
            std::string::npos);
  set_u32(bytes, kSecondDim, 100'000'000);  // 1x100000000 structs, in a file of ~300 bytes
  write_file_atomically(file, bytes);
  refused_quickly(file, {file.string(), "Normalized: damaged MAT v5 file",
                         "1x100000000 array of structs with 1 fields declares 100000000 arrays"});
}

TEST(MatStructure, NumericElementCountBeyondItsDataIsRefused) {
  TempDir dir;
  const auto file = dir / "Normalized.mat";
  std::string bytes = written_v5(file, false);
  ASSERT_EQ(u32_at(bytes, kSecondDim), 2u);
  set_u32(bytes, kSecondDim, 100'000'000);
  write_file_atomically(file, bytes);
  refused_quickly(file, {"Normalized: damaged MAT v5 file",
                         "declares 200000000 values, its data holds 32 bytes of 8-byte values"});
}

TEST(MatStructure, ByteCountBeyondTheEnclosingArrayIsRefused) {
  TempDir dir;
  const auto file = dir / "Normalized.mat";
  std::string bytes = written_v5(file, true);
  // The field names element {int8, 8 bytes: "AB01", padded} is followed by the field's array:
  // make its tag claim 1 GB.
  const std::size_t field_tag = bytes.find("AB01") + 8;
  ASSERT_EQ(u32_at(bytes, field_tag), 14u) << "miMATRIX";
  set_u32(bytes, field_tag + 4, 1u << 30);
  write_file_atomically(file, bytes);
  refused_quickly(file, {"Normalized.AB01", "declares 1073741824 bytes"});
}

// fuzz_mat's first finding (tests/fuzz/corpus/mat/): a compressed file whose inflated array tag
// declares 1.7 GB inside a 7 kB struct made matio calloc 7 GB.
TEST(MatStructure, FuzzFindingOfACompressedFileIsRefused) {
  const auto file = std::filesystem::path(LEGTUNE_SOURCE_DIR) /
                    "tests/fuzz/corpus/mat/finding-struct-count-oom.mat";
  refused_quickly(file, {"Normalized.AB01.Walk.s1.i0.jointAngles.HipAngles: damaged MAT v5 file",
                         "declares 1759634956 bytes"});
}

// fuzz_mat's second finding (tests/fuzz/corpus/mat/): a v5 file whose header's version and endian
// mark (bytes 124-127) were overwritten. matio then reads it as MAT v4, whose 20-byte header
// declares a 1.4 GB name ("MAT" at bytes 16-19): it calloc'd and cleared 1.4 GB for 675 bytes
// (over 10 s under ASan). The header is checked first now.
TEST(MatStructure, FuzzFindingOfAFileWithoutAV5HeaderIsRefused) {
  const auto file = std::filesystem::path(LEGTUNE_SOURCE_DIR) /
                    "tests/fuzz/corpus/mat/finding-not-v5-read-as-v4.mat";
  refused_quickly(file, {file.string(), "expected a MATLAB MAT file (v5 or v7.3/HDF5)",
                         "bytes 124-127 = 36 0a 00 20", "MAT v4"});
}

// A v5 header followed by zeros (type 0, size 0, eight bytes at a time) is refused at its first
// element: walking it took 60 s for 128 MB.
TEST(MatStructure, AHeaderFollowedByZerosIsRefusedAtItsFirstElement) {
  TempDir dir;
  const auto file = dir / "Normalized.mat";
  const std::string header = written_v5(file, false).substr(0, 128);
  write_file_atomically(file, header + std::string(std::size_t{32} << 20, '\0'));
  refused_quickly(file, {"the data element at byte 128 has MAT type 0",
                         "arrays (type 14) or compressed arrays (type 15)"});
}

TEST(MatStructure, OnlyV5AndV73HeadersReachMatio) {
  TempDir dir;
  const auto file = dir / "Normalized.mat";
  std::string bytes = written_v5(file, true);
  ASSERT_EQ(bytes.substr(124, 4), std::string("\x00\x01IM", 4)) << "v5, little-endian";
  // A MAT v4 file (no 128-byte header): type 0 (double, little-endian), 1x1, real, and a name
  // length of 1.4 GB, padded to the size of the v5 file.
  std::string v4(bytes.size(), '\0');
  set_u32(v4, 4, 1);
  set_u32(v4, 8, 1);
  set_u32(v4, 16, 0x54414d00u);
  write_file_atomically(file, v4);
  refused_quickly(file, {"bytes 124-127 = 00 00 00 00", "MAT v4"});
  // Every byte of the version and the endian mark counts; a version 2 file is v7.3 (HDF5).
  for (std::size_t at = 124; at < 128; ++at) {
    std::string changed = bytes;
    changed[at] = static_cast<char>(changed[at] ^ 0x04);
    write_file_atomically(file, changed);
    refused_quickly(file, {"expected a MATLAB MAT file (v5 or v7.3/HDF5)", "MAT v4"});
  }
  std::string short_file = bytes.substr(0, 100);
  write_file_atomically(file, short_file);
  refused_quickly(file, {"got a file of 100 bytes"});
}

}  // namespace
}  // namespace legtune::data
