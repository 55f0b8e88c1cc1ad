#pragma once
// Theorem 3.1 over the whole input range: the smallest loadability λ* over every input point
// (P_Ref in [pg_min, pg_max], P0_L in [0, pl_max]), with its critical cut and the corner that
// attains it (docs/audit.md §4). For a cut C the imbalance of the agreement injections is linear
// in the inputs, so min over the range of λ* = min over cuts of C(δC) / max over the box of
// ΔP_C, and each cut's worst point is a box vertex: P_G at its top and no load inside C, P_G at
// its bottom and full load outside (the frequency shift's share included).
//  - with an infinite bus, two max-flow checks are exact (the all-top and all-bottom corners);
//  - on a tree the cuts that matter are the N-1 single lines: exact;
//  - up to `enumeration_buses` buses every cut is enumerated: exact;
//  - otherwise an alternating search (a cut's worst corner, that corner's critical cut, ...)
//    from every one-bus cut gives an attained value (an upper bound of the minimum), and the DC
//    routing of the agreement injections a rigorous lower bound (1 / the DCB value).
#include <optional>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

enum class RangeLoadabilityMethod { InfiniteBus, Tree, Enumeration, Search };
template <>
struct EnumNames<RangeLoadabilityMethod> {
  static constexpr std::array<EnumName<RangeLoadabilityMethod>, 4> entries{{{RangeLoadabilityMethod::InfiniteBus, "infinite_bus"}, {RangeLoadabilityMethod::Tree, "tree"}, {RangeLoadabilityMethod::Enumeration, "enumeration"}, {RangeLoadabilityMethod::Search, "search"}}};
};

struct RangeLoadabilityOptions {
  std::size_t enumeration_buses = 20;  // enumerate all 2^(N-1) cuts up to this many buses
  std::size_t search_rounds = 25;      // most alternations per start of the search
};

struct RangeLoadability {
  bool available = false;          // the inputs are usable (checkCuts' preconditions)
  RangeLoadabilityMethod method = RangeLoadabilityMethod::Search;
  bool exact = false;              // lambda is the minimum over the range
  double lambda = 0.0;             // λ* at `corner` (+inf: no cut can carry an imbalance)
  double lambda_lower = 0.0;       // a rigorous lower bound of the minimum (== lambda when exact)
  std::optional<CriticalCut> critical_cut;  // binding at `corner`
  Injections corner;               // a range point where λ* = lambda
  std::size_t cut_checks = 0;      // checkCuts calls made
};

// `lower_bound`: a valid lower bound known from elsewhere (the DC routing: 1 / DCB value), used
// when the method is not exact. Precondition: checkNetwork(network) is empty.
[[nodiscard]] RangeLoadability rangeLoadability(const Network& network, double lower_bound,
                                                const RangeLoadabilityOptions& options = {});

// The input corner of a cut: top of the box on `side` (pref = pg_max, pload = 0), bottom off it
// (pref = pg_min, pload = pl_max); infinite buses 0.
[[nodiscard]] Injections cutCorner(const Network& network, const std::vector<bool>& side);

// max over the box of the agreement imbalance of bus set `side` (its worst corner is cutCorner).
[[nodiscard]] double worstImbalance(const Network& network, const std::vector<bool>& side);

}  // namespace cedplan
