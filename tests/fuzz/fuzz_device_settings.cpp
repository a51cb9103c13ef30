// libFuzzer harness: the device settings parser, then the controller's validation of the result
// (what `legtune export --device FILE` does with a file).
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fuzz_support.hpp"
#include "legtune/control/controller_model.hpp"
#include "legtune/package/device_settings_file.hpp"
#include "legtune/package/json_input.hpp"
#include "support/test_models.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto base = std::make_unique<legtune::control::ControllerModel>(
      legtune::test::make_controller_model());
  legtune::fuzz::expect_only_errors([&] {
    auto model = std::make_unique<legtune::control::ControllerModel>(*base);
    model->device = legtune::package::device_settings_from_json(
        legtune::package::parse_json(legtune::fuzz::as_text(data, size), "fuzz"), "fuzz");
    legtune::control::require_valid(legtune::control::validate(*model), "fuzz");
    (void)legtune::package::device_settings_json(model->device).dump();
  });
  return 0;
}
