// libFuzzer harness: a package manifest checked against a fixed model (what `controller check`
// and the leg's library do with manifest.json).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "legtune/control/model_binary.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/package/json_input.hpp"

namespace {

/// The model of the seed package (tests/fuzz/corpus/package/model.bin), whose manifest is the
/// manifest corpus's seed: mutations then reach every field comparison.
struct SeedPackage {
  std::unique_ptr<legtune::control::ControllerModel> model =
      std::make_unique<legtune::control::ControllerModel>();
  std::uint32_t crc = 0;
  std::size_t bytes = 0;
  SeedPackage() {
    const std::string bin = legtune::read_file(std::string(LEGTUNE_SOURCE_DIR) +
                                               "/tests/fuzz/corpus/package/model.bin");
    const std::vector<std::uint8_t> data(bin.begin(), bin.end());
    const legtune::control::DecodeResult r = legtune::control::decode_model(data, *model);
    if (!r.ok()) legtune::fuzz::fail("the seed model.bin does not decode");
    crc = r.payload_crc32;
    bytes = data.size();
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const SeedPackage seed;
  legtune::fuzz::expect_only_errors([&] {
    legtune::package::verify_package_manifest(
        legtune::package::parse_json(legtune::fuzz::as_text(data, size), "fuzz"), *seed.model,
        seed.crc, seed.bytes, "fuzz");
  });
  return 0;
}
