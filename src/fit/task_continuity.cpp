#include "legtune/fit/task_continuity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "legtune/core/error.hpp"

namespace legtune::fit {
namespace {

std::vector<double> distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

int index_in(const std::vector<double>& grid, double x) {
  return static_cast<int>(std::lower_bound(grid.begin(), grid.end(), x) - grid.begin());
}

/// Weights of the nearest accepted entries on each side of position i along a line, linear in the
/// coordinate; empty if one side has none.
std::vector<std::pair<int, double>> bracket(const std::vector<bool>& accepted_along,
                                            const std::vector<double>& coords, int i,
                                            const std::vector<int>& node_of) {
  int lo = i - 1, hi = i + 1;
  while (lo >= 0 && !accepted_along[static_cast<std::size_t>(lo)]) --lo;
  while (hi < static_cast<int>(coords.size()) && !accepted_along[static_cast<std::size_t>(hi)])
    ++hi;
  if (lo < 0 || hi >= static_cast<int>(coords.size())) return {};
  const double t = (coords[static_cast<std::size_t>(i)] - coords[static_cast<std::size_t>(lo)]) /
                   (coords[static_cast<std::size_t>(hi)] - coords[static_cast<std::size_t>(lo)]);
  return {{node_of[static_cast<std::size_t>(lo)], 1.0 - t},
          {node_of[static_cast<std::size_t>(hi)], t}};
}

/// The (speed, incline) node grid of a joint's fits, speed-major: node = iv · ng + ig.
struct NodeGrid {
  std::vector<double> speeds, inclines;
  std::vector<const StanceNodeFit*> at;  ///< the fit at each node, null where the task is absent

  int nv() const { return static_cast<int>(speeds.size()); }
  int ng() const { return static_cast<int>(inclines.size()); }
  int nodes() const { return nv() * ng(); }
  double speed(int iv) const { return speeds[static_cast<std::size_t>(iv)]; }
  double incline(int ig) const { return inclines[static_cast<std::size_t>(ig)]; }
  const StanceNodeFit* fit(int node) const { return at[static_cast<std::size_t>(node)]; }
  bool accepted(int node) const { return fit(node) != nullptr && fit(node)->coefficients; }
};

NodeGrid node_grid(const std::vector<StanceNodeFit>& fits) {
  NodeGrid grid;
  for (const auto& f : fits) {
    grid.speeds.push_back(f.speed_mps);
    grid.inclines.push_back(f.incline_deg);
  }
  grid.speeds = distinct(grid.speeds);
  grid.inclines = distinct(grid.inclines);
  grid.at.assign(static_cast<std::size_t>(grid.nodes()), nullptr);
  for (const auto& f : fits) {
    grid.at[static_cast<std::size_t>(index_in(grid.speeds, f.speed_mps) * grid.ng() +
                                     index_in(grid.inclines, f.incline_deg))] = &f;
  }
  return grid;
}

/// The nearest node with `filled` set, in normalized (speed, incline) distance.
int nearest_filled(const NodeGrid& grid, const std::vector<bool>& filled, int iv, int ig) {
  const int nv = grid.nv(), ng = grid.ng();
  const double sv = nv > 1 ? grid.speeds.back() - grid.speeds.front() : 1.0;
  const double sg = ng > 1 ? grid.inclines.back() - grid.inclines.front() : 1.0;
  double best = std::numeric_limits<double>::infinity();
  int best_node = -1;
  for (int j = 0; j < grid.nodes(); ++j) {
    if (!filled[static_cast<std::size_t>(j)]) continue;
    const double dv = (grid.speed(j / ng) - grid.speed(iv)) / sv;
    const double dg = (grid.incline(j % ng) - grid.incline(ig)) / sg;
    if (const double d = dv * dv + dg * dg; d < best) best = d, best_node = j;
  }
  return best_node;
}

/// Where node (iv, ig)'s coefficients come from: its own fit; else the accepted neighbours
/// bracketing it along incline, then along speed; else nothing yet (how = "nearest", no weights:
/// filled by nearest_sources once every fitted and bridged node is known).
NodeSource node_source(const NodeGrid& grid, int iv, int ig) {
  const int nv = grid.nv(), ng = grid.ng(), node = iv * ng + ig;
  NodeSource src{grid.speed(iv), grid.incline(ig), "", {}};
  if (grid.accepted(node)) {
    src.how = "fitted";
    src.weights = {{node, 1.0}};
    return src;
  }
  std::vector<bool> along_g(static_cast<std::size_t>(ng)), along_v(static_cast<std::size_t>(nv));
  std::vector<int> node_g(static_cast<std::size_t>(ng)), node_v(static_cast<std::size_t>(nv));
  for (int j = 0; j < ng; ++j) {
    node_g[static_cast<std::size_t>(j)] = iv * ng + j;
    along_g[static_cast<std::size_t>(j)] = grid.accepted(iv * ng + j);
  }
  for (int j = 0; j < nv; ++j) {
    node_v[static_cast<std::size_t>(j)] = j * ng + ig;
    along_v[static_cast<std::size_t>(j)] = grid.accepted(j * ng + ig);
  }
  src.weights = bracket(along_g, grid.inclines, ig, node_g);
  src.how = "bridged along incline";
  if (src.weights.empty()) {
    src.weights = bracket(along_v, grid.speeds, iv, node_v);
    src.how = "bridged along speed";
  }
  if (src.weights.empty()) src.how = "nearest";
  return src;
}

/// A node no accepted pair brackets takes the law of the nearest node that has one, fitted or
/// bridged (a constant extension). Counting bridged nodes keeps a corner on its own slope: the
/// 1.0 m/s −10° ankle corner, with both −10° neighbours and its −5° neighbour bridged, would
/// otherwise take the level task's law (the nearest fitted node) along a decline's kinematics.
void nearest_sources(const NodeGrid& grid, std::vector<NodeSource>& sources) {
  std::vector<bool> filled(sources.size());
  for (std::size_t j = 0; j < sources.size(); ++j) filled[j] = !sources[j].weights.empty();
  for (int node = 0; node < grid.nodes(); ++node) {
    NodeSource& src = sources[static_cast<std::size_t>(node)];
    if (!src.weights.empty()) continue;
    const int from = nearest_filled(grid, filled, node / grid.ng(), node % grid.ng());
    src.weights = sources[static_cast<std::size_t>(from)].weights;
  }
}

/// Writes node's coefficients and toe-off from its source. Toe-off is data, not a fit: every task
/// present keeps its own; only absent nodes are bridged.
void fill_node(StanceJointModel& m, const NodeGrid& grid, int node, const NodeSource& src) {
  const int n = m.order + 1;
  for (const auto& [from, w] : src.weights) {
    const StanceCoefficients& c = *grid.fit(from)->coefficients;
    for (int i = 0; i < n; ++i) {
      const auto slot = static_cast<std::size_t>(node * n + i);
      m.stiffness[slot] += w * c.stiffness[i];
      m.equilibrium_torque[slot] += w * c.equilibrium_torque[i];
      m.damping[slot] += w * c.damping[i];
    }
  }
  double& toe_off = m.toe_off_phase[static_cast<std::size_t>(node)];
  if (const auto* f = grid.fit(node)) {
    toe_off = f->toe_off_phase;
  } else {
    for (const auto& [from, w] : src.weights) toe_off += w * grid.fit(from)->toe_off_phase;
  }
}

}  // namespace

StanceContinuity build_stance_model(Joint joint, const std::vector<StanceNodeFit>& fits, int order,
                                    const StanceConstraintTables& tables) {
  if (std::none_of(fits.begin(), fits.end(),
                   [](const auto& f) { return f.coefficients.has_value(); })) {
    throw Error(std::string("stance continuity: no accepted ") + std::string(to_string(joint)) +
                " stance fit to build a model from");
  }
  const NodeGrid grid = node_grid(fits);
  const auto nodes = static_cast<std::size_t>(grid.nodes());
  StanceContinuity out;
  StanceJointModel& m = out.model;
  m.joint = joint;
  m.order = order;
  m.speeds_mps = grid.speeds;
  m.inclines_deg = grid.inclines;
  m.toe_off_phase.assign(nodes, 0.0);
  m.stiffness.assign(nodes * static_cast<std::size_t>(order + 1), 0.0);
  m.equilibrium_torque = m.damping = m.stiffness;
  m.stiffness_min = tables.stiffness_min;
  m.damping_min = tables.damping_min;
  m.damping_max = tables.damping_max;
  for (int iv = 0; iv < grid.nv(); ++iv)
    for (int ig = 0; ig < grid.ng(); ++ig) out.nodes.push_back(node_source(grid, iv, ig));
  nearest_sources(grid, out.nodes);
  for (int node = 0; node < grid.nodes(); ++node)
    fill_node(m, grid, node, out.nodes[static_cast<std::size_t>(node)]);
  return out;
}

}  // namespace legtune::fit
