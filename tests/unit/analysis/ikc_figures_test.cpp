#include "legtune/analysis/ikc_figures.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "tiny_dataset.hpp"

namespace legtune::analysis {

using data::Dataset;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(IkcFigures, TrajectoriesDrawEveryTaskWithTheBaselineBold) {
  const Dataset data = test::make_dataset(3, test::hand_trials());
  const IkcSettings settings;
  const IkcMeans means(data, settings);
  const IkcStudy study = run_ikc_study(data, means, settings);
  const std::string svg = ikc_trajectories_svg(study, means, 1);
  EXPECT_EQ(count(svg, "<polyline"), 2u * 3u);  // two tasks, three joint panels
  // The baseline curve of each panel plus its legend entry are the only 3.2 px strokes.
  EXPECT_EQ(count(svg, "stroke-width=\"3.20\""), 3u + 1u);
  for (const char* s :
       {"IKC (N·m/kg)", "Gait phase (% of stride)", "Incline (colour)", "Speed (line style)",
        "baseline task", ">Ankle<", ">Knee<", ">Hip<", "S2"}) {
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  }
  EXPECT_EQ(svg.find("SYNTHETIC"), std::string::npos);  // hand-made data are not synthetic
  EXPECT_THROW(ikc_trajectories_svg(study, means, 3), Error);
}

TEST(IkcFigures, BoxPlotHasOneBoxPerInclineAndJoint) {
  const Dataset data = test::make_dataset(3, test::hand_trials());
  const IkcStudy study = run_ikc_study(data);
  const std::string svg = improvement_boxplot_svg(study);
  // A panel per joint, a box per incline: 3 × 2 boxes in the joint colours of the paper.
  EXPECT_EQ(count(svg, "fill-opacity=\"0.6\""), 3u * 2u);
  EXPECT_EQ(count(svg, "fill=\"#2ca02c\""), 2u);  // ankle green
  for (const char* s : {"RMSE improvement (N·m/kg)", "Incline (deg)", ">+5<", ">0<", ">Ankle<",
                        ">Knee<", ">Hip<", "walking at 1 m/s"}) {
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  }
  EXPECT_EQ(svg.find("SYNTHETIC"), std::string::npos);
}

TEST(IkcFigures, WritesBothFiguresAndRefusesAFileAsDirectory) {
  const Dataset data = test::make_dataset(3, test::hand_trials());
  const IkcSettings settings;
  const IkcMeans means(data, settings);
  const IkcReport report = analyse_ikc(data, means, settings);
  const auto dir = std::filesystem::temp_directory_path() / "legtune_ikc_figures_test";
  std::filesystem::remove_all(dir);
  const auto paths = write_ikc_figures(report, means, dir / "nested");
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0].filename(), "ikc_kinetic_trajectories_S1.svg");
  for (const auto& p : paths) EXPECT_NE(read_file(p).find("</svg>"), std::string::npos);
  const auto blocker = dir / "a_file";
  write_file_atomically(blocker, "x");
  EXPECT_THROW(write_ikc_figures(report, means, blocker), Error);
  EXPECT_EQ(read_file(blocker), "x");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legtune::analysis
