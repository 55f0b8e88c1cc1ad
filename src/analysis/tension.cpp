#include "cedplan/analysis/tension.hpp"

#include "cedplan/model/bounded_gain.hpp"

#include <algorithm>
#include <cmath>

namespace cedplan {

namespace {
// x / D_m with the convention that every such term is 0 at an infinite bus, even for x = inf.
double overDamping(double x, const Bus& bus) {
  const double inv = inverseDamping(bus);
  return inv == 0.0 ? 0.0 : x * inv;
}
}  // namespace

// Lemma 6.1, eqs. (144)-(145)
TensionBounds tensionBounds(const Network& network, const FlowBounds& bounds, LineIndex line, BusIndex ced_end) {
  const BusIndex k = ced_end;
  const BusIndex m = network.otherEnd(line, k);
  const Bus& bk = network.bus(k);
  const Bus& bm = network.bus(m);
  TensionBounds t;
  t.tau_max = overDamping(bk.pg_max, bk) - overDamping(bm.pg_min, bm) + overDamping(bm.pl_max, bm);
  t.tau_min = overDamping(bk.pg_min, bk) - overDamping(bk.pl_max, bk) - overDamping(bm.pg_max, bm);
  for (const Incidence& inc : network.incident(k)) {
    if (inc.line == line) continue;
    t.tau_max -= overDamping(directedLower(network, bounds, inc.line, k), bk);
    t.tau_min -= overDamping(directedUpper(network, bounds, inc.line, k), bk);
  }
  for (const Incidence& inc : network.incident(m)) {
    if (inc.line == line) continue;
    t.tau_max += overDamping(directedUpper(network, bounds, inc.line, m), bm);
    t.tau_min += overDamping(directedLower(network, bounds, inc.line, m), bm);
  }
  return t;
}

// Definition 6.7, eq. (157)
double requiredGammaMax(const Network& network, LineIndex line, BusIndex ced_end, Placement placement,
                        const TensionBounds& tension) {
  // A lossy line: the own-end limit that keeps the far end within pmax (cedFlowLimit); under a
  // symmetric placement the tighter of the two ends'.
  const BusIndex far_end = network.otherEnd(line, ced_end);
  const double own_limit = cedFlowLimit(network, line, ced_end);
  const double pmax = placement == Placement::Asymmetric ? own_limit
                                                         : std::min(own_limit, cedFlowLimit(network, line, far_end));
  const double inv_k = inverseDamping(network.bus(ced_end));
  const double inv_m = inverseDamping(network.bus(network.otherEnd(line, ced_end)));
  const double worst = std::max(tension.tau_max / pmax, -tension.tau_min / pmax);
  const double required = placement == Placement::Asymmetric ? (worst - inv_m) / inv_k : worst / (inv_k + inv_m);
  return std::max(required, 1.0);
}

}  // namespace cedplan
