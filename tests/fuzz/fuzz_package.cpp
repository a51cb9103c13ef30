// libFuzzer harness: the leg's binary model decoder (model.bin). Each input is decoded as given
// and once more with its checksum repaired, so that mutations reach the payload's structure and
// validation instead of stopping at the CRC.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "fuzz_support.hpp"
#include "legtune/control/model_binary.hpp"

namespace {

using legtune::control::ControllerModel;

/// The decoder's output storage (~35 kB), one for the whole run and emptied before each decode: a
/// fresh allocation per input cost more than most decodes (page faults under ASan).
ControllerModel& empty_model() {
  static const auto empty = std::make_unique<const ControllerModel>();
  static const auto model = std::make_unique<ControllerModel>();
  *model = *empty;
  return *model;
}

void decode_and_check(const std::vector<std::uint8_t>& bytes) {
  using namespace legtune::control;
  ControllerModel& model = empty_model();
  const DecodeResult r = decode_model(bytes, model);
  if (!r.ok()) return;
  // A model that decodes is valid (encode_model validates first and throws if not), and encodes
  // back to the same bytes.
  std::vector<std::uint8_t> again;
  try {
    again = encode_model(model);
  } catch (const legtune::Error& e) {
    std::fprintf(stderr, "fuzz finding: decoded model fails validation: %s\n", e.what());
    std::abort();
  }
  if (again != bytes) legtune::fuzz::fail("decoded model does not re-encode");
  if (!std::isfinite(model.user_mass_kg)) legtune::fuzz::fail("non-finite mass accepted");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace legtune::control;
  std::vector<std::uint8_t> bytes(data, data + size);
  legtune::fuzz::expect_only_errors([&] {
    decode_and_check(bytes);
    if (bytes.size() < kModelHeaderBytes) return;
    const std::uint32_t crc = model_checksum(bytes);
    bool repaired = false;
    for (std::size_t i = 0; i < 4; ++i) {
      const auto byte = static_cast<std::uint8_t>(crc >> (8 * i));
      repaired = repaired || bytes[kModelChecksumOffset + i] != byte;
      bytes[kModelChecksumOffset + i] = byte;
    }
    if (repaired) decode_and_check(bytes);  // else the same bytes were just decoded
  });
  return 0;
}
