#include "legtune/data/resample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "loader_test_support.hpp"
#include "legtune/core/phase.hpp"
#include "legtune/core/units.hpp"

namespace legtune::data {
namespace {

double periodic_curve(double s) {
  return std::sin(2 * kPi * s) + 0.3 * std::cos(6 * kPi * s + 1);
}

/// Max error on the grid of the periodic spline through n jittered samples of periodic_curve.
double periodic_error(int n) {
  std::vector<double> x;
  Eigen::MatrixXd y(n, 1);
  for (int i = 0; i < n; ++i) {
    x.push_back((i + 0.5 + 0.3 * std::sin(3.0 * i)) / n);
    y(i, 0) = periodic_curve(x.back());
  }
  const Eigen::MatrixXd out = resample_to_phase_grid(x, y, ResampleScheme::kPeriodicCubicSpline);
  double worst = 0;
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    worst = std::max(worst,
                     std::abs(out(static_cast<Eigen::Index>(k), 0) - periodic_curve(phase_at(k))));
  }
  return worst;
}

TEST(Resample, PeriodicSplineConvergesAtFourthOrder) {
  const double e40 = periodic_error(40), e80 = periodic_error(80);
  EXPECT_LT(e40, 2e-3);
  EXPECT_GT(e40 / e80, 10.0) << e40 << " " << e80;  // O(h^4) halves h → /16; O(h^2) → /4
}

TEST(Resample, PeriodicSplineWrapsAcrossHeelStrike) {
  // Samples start late and end early: the grid's first and last points lie on the wrap segment.
  std::vector<double> x;
  Eigen::MatrixXd y(60, 1);
  for (int i = 0; i < 60; ++i) {
    x.push_back(0.03 + i * 0.94 / 59);
    y(i, 0) = periodic_curve(x.back());
  }
  const Eigen::MatrixXd out = resample_to_phase_grid(x, y, ResampleScheme::kPeriodicCubicSpline);
  EXPECT_NEAR(out(0, 0), periodic_curve(0.0), 2e-3);
  EXPECT_NEAR(out(149, 0), periodic_curve(phase_at(149)), 2e-3);
}

TEST(Resample, NotAKnotReproducesCubicsExactly) {
  const auto cubic = [](double s) { return 2 * s * s * s - 0.7 * s * s + 0.1 * s - 3; };
  std::vector<double> x = {0.0};
  for (int i = 1; i < 25; ++i) x.push_back(x.back() + 0.03 + 0.01 * (i % 3));
  x.push_back(0.999);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(x.size()), 2);
  for (std::size_t i = 0; i < x.size(); ++i) {
    y(static_cast<Eigen::Index>(i), 0) = cubic(x[i]);
    y(static_cast<Eigen::Index>(i), 1) = -cubic(x[i]);
  }
  const Eigen::MatrixXd out = resample_to_phase_grid(x, y, ResampleScheme::kNotAKnotCubicSpline);
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    EXPECT_NEAR(out(static_cast<Eigen::Index>(k), 0), cubic(phase_at(k)), 1e-12);
    EXPECT_NEAR(out(static_cast<Eigen::Index>(k), 1), -cubic(phase_at(k)), 1e-12);
  }
}

TEST(Resample, GridStridesPassThroughBitForBit) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n;
  std::vector<double> x;
  Eigen::MatrixXd y(static_cast<Eigen::Index>(kPhasePoints), 3);
  for (std::size_t k = 0; k < kPhasePoints; ++k) {
    x.push_back(phase_at(k));
    for (int c = 0; c < 3; ++c) y(static_cast<Eigen::Index>(k), c) = n(rng);
  }
  y(5, 1) = -0.0;
  EXPECT_TRUE(is_phase_grid(x));
  for (auto scheme : {ResampleScheme::kPeriodicCubicSpline, ResampleScheme::kNotAKnotCubicSpline}) {
    const Eigen::MatrixXd out = resample_to_phase_grid(x, y, scheme);
    ASSERT_EQ(out.rows(), y.rows());
    EXPECT_EQ(
        std::memcmp(out.data(), y.data(), sizeof(double) * static_cast<std::size_t>(y.size())), 0);
  }
}

TEST(Resample, RejectsBadPhases) {
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(5, 1);
  test::expect_error(
      [&] {
        resample_to_phase_grid(std::vector<double>{0, 0.2, 0.2, 0.5, 0.7}, y,
                               ResampleScheme::kPeriodicCubicSpline);
      },
      {"phase", "strictly increasing"});
  test::expect_error(
      [&] {
        resample_to_phase_grid(std::vector<double>{0, 0.2, 0.4, 0.5, 1.0}, y,
                               ResampleScheme::kPeriodicCubicSpline);
      },
      {"phase", "[0, 1)"});
  test::expect_error(
      [&] {
        resample_to_phase_grid(std::vector<double>{0.1, 0.2, 0.4, 0.5, 0.999}, y,
                               ResampleScheme::kNotAKnotCubicSpline);
      },
      {"phase", "covering"});
}

}  // namespace
}  // namespace legtune::data
