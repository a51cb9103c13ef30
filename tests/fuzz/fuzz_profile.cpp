// libFuzzer harness: the profile parser (checked JSON reader + profile_from_json).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/package/json_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = legtune::fuzz::as_text(data, size);
  legtune::fuzz::expect_only_errors([&] {
    const legtune::tuning::Profile p =
        legtune::io::profile_from_json(legtune::package::parse_json(text, "fuzz"), "fuzz");
    // What loads must save and load back to the same profile.
    const auto again = legtune::io::profile_from_json(
        legtune::package::parse_json(legtune::io::profile_to_json(p).dump(), "again"), "again");
    if (!(again == p)) legtune::fuzz::fail("profile does not round-trip");
  });
  return 0;
}
