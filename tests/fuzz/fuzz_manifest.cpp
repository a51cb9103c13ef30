// libFuzzer harness: a package manifest checked against a fixed model (what `controller check`
// and the leg's library do with manifest.json).
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fuzz_support.hpp"
#include "legtune/control/model_binary.hpp"
#include "legtune/io/controller_package.hpp"
#include "legtune/io/json_input.hpp"
#include "unit/control/test_models.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto model = std::make_unique<legtune::control::ControllerModel>(
      legtune::control::testing::make_controller_model());
  static const std::size_t bytes = legtune::control::encode_model(*model).size();
  static const std::uint32_t crc =
      legtune::control::model_checksum(legtune::control::encode_model(*model));
  legtune::fuzz::expect_only_errors([&] {
    legtune::io::verify_package_manifest(
        legtune::io::parse_json(legtune::fuzz::as_text(data, size), "fuzz"), *model, crc, bytes,
        "fuzz");
  });
  return 0;
}
