#pragma once
#include "legtune/data/dataset.hpp"
#include "legtune/data/synthetic.hpp"

// The embedded synthetic population, the data set most tests fit, tune and replay.

namespace legtune::test {

/// Generated once per test program (every caller shares it; it is never modified).
inline const data::Dataset& population() {
  static const data::Dataset d = data::generate_synthetic_population();
  return d;
}

}  // namespace legtune::test
