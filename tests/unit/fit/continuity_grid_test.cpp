#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "legtune/core/gait_model.hpp"
#include "legtune/fit/task_continuity.hpp"

// Continuity over task on hand-made node fits (no data, no solver), checked against formulas
// written here: an independent bilinear interpolation with clamping, explicit shifted-Legendre
// polynomials, and the documented bridging rules (linear along incline between the nearest
// accepted inclines, else along speed, else the nearest node in range-normalized distance). The
// grids are non-uniform and the bridged nodes sit off the midpoint, so swapped weights show.

namespace legtune::fit {
namespace {

constexpr int kOrder = 4, kN = kOrder + 1;

/// A smooth, deliberately non-bilinear coefficient field, distinct per quantity and index.
double field(int quantity, int i, double v, double g) {
  return (quantity == 0   ? 3.0
          : quantity == 1 ? 0.4
                          : 0.05) *
             (1.0 + 0.1 * i) +
         0.3 * std::sin(2.1 * v + 0.4 * i + quantity) + 0.002 * g * g - 0.01 * g * v +
         0.05 * i * std::cos(0.15 * g);
}

StanceCoefficients coefficients_at(double v, double g) {
  StanceCoefficients c;
  c.stiffness.resize(kN);
  c.equilibrium_torque.resize(kN);
  c.damping.resize(kN);
  for (int i = 0; i < kN; ++i) {
    c.stiffness[i] = field(0, i, v, g);
    c.equilibrium_torque[i] = field(1, i, v, g);
    c.damping[i] = field(2, i, v, g);
  }
  return c;
}
double toe_off_at(double v, double g) {
  return 0.62 - 0.05 * (v - 1.0) + 0.002 * g;
}

struct Grid {
  std::vector<double> speeds, inclines;
};

/// One StanceNodeFit per grid point except `absent`; `excluded` ones carry no coefficients.
std::vector<StanceNodeFit> node_fits(const Grid& grid,
                                     const std::vector<std::pair<int, int>>& excluded,
                                     const std::vector<std::pair<int, int>>& absent = {}) {
  auto in = [](const std::vector<std::pair<int, int>>& list, int a, int b) {
    return std::find(list.begin(), list.end(), std::pair{a, b}) != list.end();
  };
  std::vector<StanceNodeFit> fits;
  // Deliberately not in grid order: the builder must sort.
  for (int b = static_cast<int>(grid.inclines.size()) - 1; b >= 0; --b) {
    for (int a = 0; a < static_cast<int>(grid.speeds.size()); ++a) {
      if (in(absent, a, b)) continue;
      const double v = grid.speeds[static_cast<std::size_t>(a)],
                   g = grid.inclines[static_cast<std::size_t>(b)];
      StanceNodeFit f{v, g, std::nullopt, toe_off_at(v, g)};
      if (!in(excluded, a, b)) f.coefficients = coefficients_at(v, g);
      fits.push_back(f);
    }
  }
  return fits;
}

StanceConstraintTables tables() {
  return {{0.5, 0.4, 0.4}, {0.0, 0.0, 0.0}, {2.0, 2.0, 2.0}};
}

/// Shifted Legendre P̃0..P̃4 written out.
double legendre_sum(const std::vector<double>& c, double x) {
  const double p[5] = {1.0, 2 * x - 1, 6 * x * x - 6 * x + 1,
                       20 * x * x * x - 30 * x * x + 12 * x - 1,
                       70 * x * x * x * x - 140 * x * x * x + 90 * x * x - 20 * x + 1};
  double s = 0.0;
  for (int i = 0; i < 5; ++i) s += c[static_cast<std::size_t>(i)] * p[i];
  return s;
}

/// Per-node values (toe-off and the three coefficient blocks) as the rules define them.
struct NodeValues {
  double toe_off;
  std::vector<double> k, p, b;
};
NodeValues mix(const std::vector<std::pair<std::pair<double, double>, double>>& weighted) {
  NodeValues out{0.0, std::vector<double>(kN, 0.0), std::vector<double>(kN, 0.0),
                 std::vector<double>(kN, 0.0)};
  for (const auto& [task, w] : weighted) {
    const StanceCoefficients c = coefficients_at(task.first, task.second);
    out.toe_off += w * toe_off_at(task.first, task.second);
    for (int i = 0; i < kN; ++i) {
      out.k[static_cast<std::size_t>(i)] += w * c.stiffness[i];
      out.p[static_cast<std::size_t>(i)] += w * c.equilibrium_torque[i];
      out.b[static_cast<std::size_t>(i)] += w * c.damping[i];
    }
  }
  return out;
}

/// Independent bilinear interpolation with clamping over per-node values.
ImpedanceParams expected_at(const Grid& grid, const std::vector<NodeValues>& nodes, double s,
                            double v, double g) {
  auto bracket = [](const std::vector<double>& axis, double x, int& lo, double& t) {
    x = std::clamp(x, axis.front(), axis.back());
    lo = 0;
    while (lo + 2 < static_cast<int>(axis.size()) && x > axis[static_cast<std::size_t>(lo + 1)])
      ++lo;
    if (axis.size() == 1) {
      t = 0.0;
      return;
    }
    t = (x - axis[static_cast<std::size_t>(lo)]) /
        (axis[static_cast<std::size_t>(lo + 1)] - axis[static_cast<std::size_t>(lo)]);
  };
  int a = 0, b = 0;
  double tv = 0.0, tg = 0.0;
  bracket(grid.speeds, v, a, tv);
  bracket(grid.inclines, g, b, tg);
  const int ng = static_cast<int>(grid.inclines.size());
  auto node = [&](int da, int db) -> const NodeValues& {
    return nodes[static_cast<std::size_t>((a + da) * ng + b + db)];
  };
  const double w[4] = {(1 - tv) * (1 - tg), (1 - tv) * tg, tv * (1 - tg), tv * tg};
  const NodeValues* n[4] = {&node(0, 0), &node(0, 1), &node(1, 0), &node(1, 1)};
  double toe_off = 0.0;
  std::vector<double> k(kN, 0.0), p(kN, 0.0), bb(kN, 0.0);
  for (int c = 0; c < 4; ++c) {
    toe_off += w[c] * n[c]->toe_off;
    for (std::size_t i = 0; i < kN; ++i) {
      k[i] += w[c] * n[c]->k[i];
      p[i] += w[c] * n[c]->p[i];
      bb[i] += w[c] * n[c]->b[i];
    }
  }
  const double x = std::min(s / toe_off, 1.0);
  ImpedanceParams out;
  out.stiffness = legendre_sum(k, x);
  out.damping = legendre_sum(bb, x);
  out.equilibrium = legendre_sum(p, x) / out.stiffness;
  return out;
}

void expect_model_matches(const StanceJointModel& m, const Grid& grid,
                          const std::vector<NodeValues>& nodes, std::uint32_t seed) {
  std::mt19937 rng(seed);
  // Beyond the grid on every side too: the task clamps.
  std::uniform_real_distribution<double> s(0.0, 0.999),
      v(grid.speeds.front() - 0.2, grid.speeds.back() + 0.2),
      g(grid.inclines.front() - 4.0, grid.inclines.back() + 4.0);
  for (int k = 0; k < 2000; ++k) {
    const double si = s(rng), vi = v(rng), gi = g(rng);
    const ImpedanceParams want = expected_at(grid, nodes, si, vi, gi);
    const ImpedanceParams got = evaluate_stance_unprojected(m, si, vi, gi);
    ASSERT_NEAR(got.stiffness, want.stiffness, 1e-12 * (1 + std::abs(want.stiffness)))
        << "s " << si << " v " << vi << " incline " << gi;
    ASSERT_NEAR(got.damping, want.damping, 1e-12) << "s " << si << " v " << vi << " " << gi;
    ASSERT_NEAR(got.equilibrium, want.equilibrium, 1e-10) << "s " << si << " v " << vi << " " << gi;
  }
}

/// Node values when every node is its own fit.
std::vector<NodeValues> own_nodes(const Grid& grid) {
  std::vector<NodeValues> nodes;
  for (double v : grid.speeds)
    for (double g : grid.inclines) nodes.push_back(mix({{{v, g}, 1.0}}));
  return nodes;
}

TEST(ContinuityGrid, FullGridIsBilinearInTaskAtEveryPhaseAndClampsOutside) {
  const Grid grid{{0.6, 0.8, 1.3}, {-10.0, -4.0, 0.0, 7.0, 12.0}};
  const StanceContinuity c =
      build_stance_model(Joint::kKnee, node_fits(grid, {}), kOrder, tables());
  EXPECT_EQ(c.model.speeds_mps, grid.speeds);
  EXPECT_EQ(c.model.inclines_deg, grid.inclines);
  for (const NodeSource& n : c.nodes) EXPECT_EQ(n.how, "fitted");
  expect_model_matches(c.model, grid, own_nodes(grid), 1);
}

TEST(ContinuityGrid, ExcludedNodesBridgeAlongInclineOffTheMidpoint) {
  const Grid grid{{0.8, 1.0, 1.2}, {-10.0, -5.0, 0.0, 5.0, 10.0}};
  // At 1.0 m/s the 0° and +5° fits are excluded: both lie between −5° and +10°.
  const StanceContinuity c =
      build_stance_model(Joint::kAnkle, node_fits(grid, {{1, 2}, {1, 3}}), kOrder, tables());
  std::vector<NodeValues> nodes = own_nodes(grid);
  nodes[1 * 5 + 2] = mix({{{1.0, -5.0}, 2.0 / 3.0}, {{1.0, 10.0}, 1.0 / 3.0}});
  nodes[1 * 5 + 3] = mix({{{1.0, -5.0}, 1.0 / 3.0}, {{1.0, 10.0}, 2.0 / 3.0}});
  // Toe-off is data: excluded tasks keep their own.
  nodes[1 * 5 + 2].toe_off = toe_off_at(1.0, 0.0);
  nodes[1 * 5 + 3].toe_off = toe_off_at(1.0, 5.0);
  EXPECT_EQ(c.nodes[1 * 5 + 2].how, "bridged along incline");
  EXPECT_EQ(c.nodes[1 * 5 + 3].how, "bridged along incline");
  for (int i = 0; i < kN; ++i) {
    EXPECT_NEAR(c.model.stiffness[(1 * 5 + 2) * kN + i],
                nodes[1 * 5 + 2].k[static_cast<std::size_t>(i)], 1e-13);
  }
  expect_model_matches(c.model, grid, nodes, 2);
}

TEST(ContinuityGrid, NodesWithoutAnInclineBracketBridgeAlongSpeed) {
  // Non-uniform speeds; the +10° column has exclusions at 0.9 and 1.0 m/s (no accepted incline
  // above them at their speed), so they bridge between 0.8 and 1.3 m/s at +10°. The task
  // (1.0 m/s, −10°) is absent from the data altogether: it bridges along incline? No — −10° is
  // the lowest incline, so along speed as well, and its toe-off is bridged too.
  const Grid grid{{0.8, 0.9, 1.0, 1.3}, {-10.0, 0.0, 10.0}};
  const StanceContinuity c = build_stance_model(
      Joint::kKnee, node_fits(grid, {{1, 2}, {2, 2}}, {{2, 0}}), kOrder, tables());
  std::vector<NodeValues> nodes = own_nodes(grid);
  const double t09 = (0.9 - 0.8) / (1.3 - 0.8), t10 = (1.0 - 0.8) / (1.3 - 0.8);
  nodes[1 * 3 + 2] = mix({{{0.8, 10.0}, 1 - t09}, {{1.3, 10.0}, t09}});
  nodes[1 * 3 + 2].toe_off = toe_off_at(0.9, 10.0);
  nodes[2 * 3 + 2] = mix({{{0.8, 10.0}, 1 - t10}, {{1.3, 10.0}, t10}});
  nodes[2 * 3 + 2].toe_off = toe_off_at(1.0, 10.0);
  const double t = (1.0 - 0.9) / (1.3 - 0.9);  // absent (1.0, −10): between 0.9 and 1.3
  nodes[2 * 3 + 0] = mix({{{0.9, -10.0}, 1 - t}, {{1.3, -10.0}, t}});
  for (int node : {1 * 3 + 2, 2 * 3 + 2, 2 * 3 + 0})
    EXPECT_EQ(c.nodes[static_cast<std::size_t>(node)].how, "bridged along speed") << node;
  EXPECT_NEAR(c.model.toe_off_phase[2 * 3 + 0], nodes[2 * 3 + 0].toe_off, 1e-15);
  expect_model_matches(c.model, grid, nodes, 3);
}

TEST(ContinuityGrid, NearestNodeUsesRangeNormalizedDistance) {
  // The corner (1.2 m/s, +10°) has no bracket on either axis. Its candidates: (1.0, +10°) is one
  // speed step away, 0.2/0.4 = 0.5 of the speed range; (1.2, +5°) one incline step, 5/20 = 0.25
  // of the incline range: the nearest. In raw units (0.2 m/s vs 5 degrees) it would be the other.
  const Grid grid{{0.8, 1.0, 1.2}, {-10.0, -5.0, 0.0, 5.0, 10.0}};
  const StanceContinuity c =
      build_stance_model(Joint::kKnee, node_fits(grid, {{2, 4}}), kOrder, tables());
  EXPECT_EQ(c.nodes[2 * 5 + 4].how, "nearest");
  std::vector<NodeValues> nodes = own_nodes(grid);
  nodes[2 * 5 + 4] = mix({{{1.2, 5.0}, 1.0}});
  nodes[2 * 5 + 4].toe_off = toe_off_at(1.2, 10.0);
  expect_model_matches(c.model, grid, nodes, 4);
}

TEST(ContinuityGrid, ACornerWithoutABracketTakesItsNearestBridgedNeighbour) {
  // The case study's ankle: −10° excluded at every speed and −5° at 1.0 m/s. (1.0, −5°) is bridged
  // along speed; the corner (1.0, −10°) has no bracket on either axis, and its nearest node with a
  // law is that bridged neighbour (0.25 of the incline range), not the level fit (0.5).
  const Grid grid{{0.8, 1.0, 1.2}, {-10.0, -5.0, 0.0, 5.0, 10.0}};
  const StanceContinuity c = build_stance_model(
      Joint::kAnkle, node_fits(grid, {{0, 0}, {1, 0}, {2, 0}, {1, 1}}), kOrder, tables());
  EXPECT_EQ(c.nodes[1 * 5 + 1].how, "bridged along speed");
  EXPECT_EQ(c.nodes[1 * 5 + 0].how, "nearest");
  std::vector<NodeValues> nodes = own_nodes(grid);
  nodes[1 * 5 + 1] = mix({{{0.8, -5.0}, 0.5}, {{1.2, -5.0}, 0.5}});
  nodes[1 * 5 + 1].toe_off = toe_off_at(1.0, -5.0);
  nodes[1 * 5 + 0] = mix({{{0.8, -5.0}, 0.5}, {{1.2, -5.0}, 0.5}});
  nodes[1 * 5 + 0].toe_off = toe_off_at(1.0, -10.0);
  nodes[0 * 5 + 0] = mix({{{0.8, -5.0}, 1.0}});  // nearest: its own speed's −5° fit
  nodes[0 * 5 + 0].toe_off = toe_off_at(0.8, -10.0);
  nodes[2 * 5 + 0] = mix({{{1.2, -5.0}, 1.0}});
  nodes[2 * 5 + 0].toe_off = toe_off_at(1.2, -10.0);
  expect_model_matches(c.model, grid, nodes, 5);
}

TEST(ContinuityGrid, EveryNodeIsAConvexCombinationOfAcceptedFits) {
  const Grid grid{{0.8, 1.0, 1.2}, {-10.0, -5.0, 0.0, 5.0, 10.0}};
  const StanceContinuity c = build_stance_model(
      Joint::kKnee, node_fits(grid, {{0, 0}, {1, 2}, {1, 3}, {2, 4}, {2, 3}}, {{0, 4}}), kOrder,
      tables());
  ASSERT_EQ(c.nodes.size(), 15u);
  for (const NodeSource& n : c.nodes) {
    double sum = 0.0;
    for (const auto& [node, w] : n.weights) {
      EXPECT_GE(w, 0.0) << n.how;
      sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-15) << n.speed_mps << " " << n.incline_deg << " " << n.how;
  }
  EXPECT_EQ(c.model.stiffness_min, tables().stiffness_min);
}

}  // namespace
}  // namespace legtune::fit
