// libFuzzer harness: the Normalized.mat loader (matio, MAT v5). matio reads files, so each input
// is written to one file in a private temporary directory first: on /dev/shm (tmpfs) where the
// machine has it, since on a disk file system rewriting the file costs more than reading it (on
// ext4 each truncate-and-rewrite flushed the file to disk: ~250 executions/s instead of ~2,300).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fuzz_support.hpp"
#include "legtune/data/reznick_mat.hpp"

namespace {

std::filesystem::path scratch_dir;

void remove_scratch() {
  std::error_code ignored;
  std::filesystem::remove_all(scratch_dir, ignored);
}

std::filesystem::path scratch_file() {
  std::error_code ignored;
  const bool shm =
      std::filesystem::is_directory("/dev/shm", ignored) && ::access("/dev/shm", W_OK) == 0;
  std::string dir = std::string(shm ? "/dev/shm" : "/tmp") + "/legtune-fuzz-mat-XXXXXX";
  if (::mkdtemp(dir.data()) == nullptr) legtune::fuzz::fail("mkdtemp");
  scratch_dir = dir;
  std::atexit(remove_scratch);
  return scratch_dir / "input.mat";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = scratch_file();
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (f == nullptr) legtune::fuzz::fail("cannot write the scratch file");
  if (size > 0 && std::fwrite(data, 1, size, f) != size) legtune::fuzz::fail("short write");
  std::fclose(f);
  legtune::fuzz::expect_only_errors(
      [&] { (void)legtune::data::read_reznick_mat(file, legtune::data::LoadSettings{}); });
  return 0;
}
