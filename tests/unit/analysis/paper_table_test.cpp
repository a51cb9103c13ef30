#include <gtest/gtest.h>

#include <vector>

#include "legtune/analysis/paired_t_test.hpp"
#include "paper_table.hpp"

namespace legtune::analysis {
namespace {

// The paper reports one-tailed paired p = 0.002, 0.011, 0.003 for ankle, knee and hip; a paired
// test over its table's ten subject averages (df = 9) gives p = 0.0016, 0.0115, 0.0033, which is
// how those values arise.
using namespace paper;

TEST(PaperTable, PerSubjectPairedTestReproducesThePublishedPValues) {
  const TTestResult ankle = paired_t_test(kAnkleWalk, kAnkleLoo, Alternative::kLess);
  const TTestResult knee = paired_t_test(kKneeWalk, kKneeLoo, Alternative::kLess);
  const TTestResult hip = paired_t_test(kHipWalk, kHipLoo, Alternative::kLess);
  for (const TTestResult* t : {&ankle, &knee, &hip}) EXPECT_EQ(t->df, 9.0);
  EXPECT_NEAR(ankle.p, 0.0016, 0.00005);
  EXPECT_NEAR(knee.p, 0.0115, 0.00005);
  EXPECT_NEAR(hip.p, 0.0033, 0.00005);
  // Rounded as the paper prints them.
  EXPECT_NEAR(ankle.p, 0.002, 0.0005);
  EXPECT_NEAR(knee.p, 0.011, 0.0005);
  EXPECT_NEAR(hip.p, 0.003, 0.0005);
}

TEST(PaperTable, CellShareIs26Of30) {
  int wins = 0;
  for (const auto& [walk, loo] : {std::pair{&kAnkleWalk, &kAnkleLoo}, {&kKneeWalk, &kKneeLoo},
                                  {&kHipWalk, &kHipLoo}}) {
    for (std::size_t s = 0; s < walk->size(); ++s) wins += (*walk)[s] < (*loo)[s] ? 1 : 0;
  }
  // The paper's "76 %" is therefore not a count over these cells (26/30 = 87 %).
  EXPECT_EQ(wins, 26);
}

TEST(PaperTable, AverageColumnIsTheMeanOfEachRow) {
  // As printed in the table's Average column (three decimals): the rows are typed in right.
  EXPECT_NEAR(mean(kAnkleWalk), 0.104, 0.0005);
  EXPECT_NEAR(mean(kKneeWalk), 0.108, 0.0005);
  EXPECT_NEAR(mean(kHipWalk), 0.113, 0.0005);
  EXPECT_NEAR(mean(kAnkleLoo), 0.189, 0.0005);
  EXPECT_NEAR(mean(kKneeLoo), 0.132, 0.0005);
  EXPECT_NEAR(mean(kHipLoo), 0.163, 0.0005);
}

}  // namespace
}  // namespace legtune::analysis
