// libFuzzer harness: the long-format gait CSV parser (with resampling, toe-off detection and the
// plausibility checks), what `--data FILE.csv` runs.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "legtune/data/csv_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  legtune::fuzz::expect_only_errors([&] {
    (void)legtune::data::parse_csv(legtune::fuzz::as_text(data, size), "fuzz.csv",
                                   legtune::data::LoadSettings{});
  });
  return 0;
}
