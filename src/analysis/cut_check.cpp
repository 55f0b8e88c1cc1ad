#include "cedplan/analysis/cut_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "analysis/cut_graph.hpp"
#include "analysis/cut_injections.hpp"
#include "analysis/cut_loadability.hpp"
#include "analysis/cut_tolerances.hpp"

namespace cedplan {

namespace {

CutCheck unusableInputs() {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  CutCheck check;
  check.finite_inputs = false;
  check.delta_omega_com = kNaN;
  check.max_excess = kNaN;
  check.loadability = kNaN;
  return check;
}

// max(1, sum |P_Ref| + sum |P0_L|) over the non-infinite buses: the scale of the rounding in a_k.
double inputScale(const Network& network, const Injections& inputs) {
  double scale = 0.0;
  for (std::size_t k = 0; k < network.numBuses(); ++k) {
    if (network.bus(BusIndex{k}).kind == BusKind::Infinite) continue;
    scale += std::abs(inputs.pref[k]) + std::abs(inputs.pload[k]);
  }
  return std::max(1.0, scale);
}

// The node cut in bus and line terms: buses of the positive side in bus order, crossing lines in
// line order.
CriticalCut toCriticalCut(const Network& network, const detail::CutGraph& graph, const detail::NodeCut& cut) {
  CriticalCut critical;
  for (std::size_t k = 0; k < network.numBuses(); ++k)
    if (cut.side[graph.node_of_bus[k]]) critical.buses.push_back(BusIndex{k});
  for (std::size_t l = 0; l < graph.edges.size(); ++l) {
    const detail::CutGraph::Edge& e = graph.edges[l];
    if (cut.side[e.a] != cut.side[e.b]) critical.lines.push_back(LineIndex{l});
  }
  critical.imbalance = cut.imbalance;
  critical.capacity = cut.capacity;
  return critical;
}

}  // namespace

// Theorem 3.1 (SPEC §4)
CutCheck checkCuts(const Network& network, const Injections& inputs) {
  if (!detail::cutInputsUsable(network, inputs)) return unusableInputs();

  detail::AgreementInjections agreement = detail::agreementInjections(network, inputs);
  const detail::CutGraph graph = detail::makeCutGraph(network, agreement.a);

  CutCheck check;
  check.delta_omega_com = agreement.delta_omega_com;
  check.injections = std::move(agreement.a);
  check.exact = network.isRadial() && network.isLossless();  // Theorem 3.1 is sufficient on lossless trees only
  if (graph.positive_total <= detail::kZeroInjectionTolerance * inputScale(network, inputs)) {
    check.loadability = std::numeric_limits<double>::infinity();
    return check;  // a = 0: every cut balanced, nothing to route
  }

  // Gale/Hoffman: a is routable with |f| <= C iff no cut has a(S) > C(delta S); the deficit of
  // one max-flow is the largest such excess.
  const detail::Routing routing = detail::routeScaled(graph, 1.0);
  const double excess_tolerance = detail::kCutExcessTolerance * std::max(1.0, graph.positive_total);
  check.equilibrium_excluded = routing.unrouted > excess_tolerance;
  check.max_excess = check.equilibrium_excluded ? routing.unrouted : 0.0;

  std::optional<detail::NodeCut> seed;
  if (check.equilibrium_excluded) seed = routing.min_cut;
  const detail::Loadability margin = detail::loadabilityMargin(graph, seed);
  check.loadability = margin.lambda;
  check.critical_cut = toCriticalCut(network, graph, margin.critical);
  return check;
}

// Theorem 3.1 at each piece of the scenario's piecewise-constant inputs
ScenarioCutCheck checkScenarioCuts(const Network& network, const Scenario& scenario) {
  ScenarioCutCheck result;
  // The initial inputs (the steady state the scenario starts from, before a step at t = 0 too),
  // then the inputs after each step.
  result.pieces.push_back({0.0, checkCuts(network, initialInputs(scenario, network.numBuses()))});
  for (const ScenarioStep& step : scenario.steps) {
    result.pieces.push_back({step.at, checkCuts(network, inputsAt(scenario, network.numBuses(), step.at))});
    if (result.pieces.back().check.loadability < result.pieces[result.worst].check.loadability)
      result.worst = result.pieces.size() - 1;
  }
  return result;
}

bool ScenarioCutCheck::equilibriumExcluded() const {
  return std::any_of(pieces.begin(), pieces.end(), [](const PieceCutCheck& p) { return p.check.equilibrium_excluded; });
}

}  // namespace cedplan
