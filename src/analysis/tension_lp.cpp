#include <algorithm>
#include <string>

#include "cedplan/analysis/exact_tension.hpp"

namespace cedplan {

namespace {
// x / D with every such term 0 at an infinite bus, even for x = +-inf (SPEC §8).
double overDamping(double x, const Bus& bus) {
  const double inv = inverseDamping(bus);
  return inv == 0.0 ? 0.0 : x * inv;
}

// +1 when line l leaves bus a in its from -> to direction: f(a -> other end) = sign * f_l.
double outward(const Network& network, LineIndex l, BusIndex a) { return network.line(l).from == a ? 1.0 : -1.0; }

double solved(FlowRelaxation& relaxation, std::span<const RelaxationTerm> terms, int sense, const Network& network,
              LineIndex line) {
  const RelaxationOptimum optimum = relaxation.optimize(terms, sense);
  if (optimum.status == LpStatus::Optimal || optimum.status == LpStatus::Unbounded) return optimum.value;
  throw LpSolveError(std::string("exact tension bound of key line ") + network.line(line).id + " (" +
                     (sense > 0 ? "tau_max" : "tau_min") + "): " + optimum.message);
}
}  // namespace

ExactTension::ExactTension(const Network& network, const KeyLineSet& key, FlowRelaxationOptions options)
    : network_(network), relaxation_(network, key, options) {}

// Lemma 6.1 with the flow terms of eqs. (144)-(145) maximized jointly (docs/lp-method.md).
TensionBounds ExactTension::bounds(LineIndex line, BusIndex ced_end) {
  const BusIndex k = ced_end;
  const BusIndex m = network_.otherEnd(line, k);
  const Bus& bk = network_.bus(k);
  const Bus& bm = network_.bus(m);
  const double inv_k = inverseDamping(bk);
  const double inv_m = inverseDamping(bm);
  // tau = (P_Ref,k - P0_L,k - sum_{l != line} f(k->l)) / D_k - (P_Ref,m - P0_L,m - sum_{p != line} f(m->p)) / D_m
  terms_.clear();
  if (inv_k != 0.0)
    for (const Incidence& inc : network_.incident(k))
      if (inc.line != line)
        terms_.push_back({RelaxationTerm::Column::Flow, inc.line.value(), -inv_k * outward(network_, inc.line, k)});
  if (inv_m != 0.0)
    for (const Incidence& inc : network_.incident(m))
      if (inc.line != line)
        terms_.push_back({RelaxationTerm::Column::Flow, inc.line.value(), inv_m * outward(network_, inc.line, m)});

  TensionBounds t;
  t.tau_max = overDamping(bk.pg_max, bk) - overDamping(bm.pg_min, bm) + overDamping(bm.pl_max, bm);
  t.tau_min = overDamping(bk.pg_min, bk) - overDamping(bk.pl_max, bk) - overDamping(bm.pg_max, bm);
  if (terms_.empty()) return t;  // k and m carry no other line: the inputs alone
  t.tau_max += solved(relaxation_, terms_, +1, network_, line);
  t.tau_min += solved(relaxation_, terms_, -1, network_, line);
  return t;
}

TensionBounds exactTensionBounds(const Network& network, const KeyLineSet& key, LineIndex line, BusIndex ced_end,
                                 const FlowRelaxationOptions& options) {
  ExactTension exact(network, key, options);
  return exact.bounds(line, ced_end);
}

TensionBounds tighterTension(const TensionBounds& a, const TensionBounds& b) {
  return {std::min(a.tau_max, b.tau_max), std::max(a.tau_min, b.tau_min)};
}

}  // namespace cedplan
