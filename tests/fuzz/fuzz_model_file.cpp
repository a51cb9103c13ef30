// libFuzzer harness: the model file parser (legtune-model JSON). Each input is parsed as given
// and, if it is a JSON object, once more with its checksum repaired, so that mutations reach the
// model's fields instead of stopping at the checksum. A model that loads must save and load back
// to the same file text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/package/json_input.hpp"

namespace {

void expect_round_trip(const legtune::io::ModelFile& loaded) {
  const std::string text = legtune::io::model_file_text(loaded);
  std::string again;
  try {
    again = legtune::io::model_file_text(legtune::io::parse_model_file(text, "saved"));
  } catch (const legtune::Error& e) {
    std::fprintf(stderr, "fuzz finding: a saved model does not load back: %s\n", e.what());
    std::abort();
  }
  if (again != text) legtune::fuzz::fail("model file does not round-trip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using nlohmann::json;
  const std::string_view text = legtune::fuzz::as_text(data, size);
  legtune::fuzz::expect_only_errors([&] {
    // parse_model_file starts with this very call: text that is not JSON stops both here, so it
    // is parsed once, not twice (the parse is most of an execution's time).
    json j = legtune::package::parse_json(text, "fuzz");
    legtune::fuzz::expect_only_errors([&] { (void)legtune::io::parse_model_file(text, "fuzz"); });
    if (!j.is_object()) return;
    j.erase("checksum_fnv1a64");
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx",
                  static_cast<unsigned long long>(legtune::io::fnv1a64(j.dump())));
    j["checksum_fnv1a64"] = hex;
    expect_round_trip(legtune::io::parse_model_file(j.dump(), "fuzz"));
  });
  return 0;
}
