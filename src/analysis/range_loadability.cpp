#include "cedplan/analysis/range_loadability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace cedplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Net injection box of the inputs: s = P_Ref - P0_L in [pg_min - pl_max, pg_max].
struct Box {
  double min = 0.0;
  double max = 0.0;
};

double crossingCapacity(const Network& network, const std::vector<bool>& side) {
  double cap = 0.0;
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& line = network.line(LineIndex{l});
    if (side[line.from.value()] != side[line.to.value()]) cap += network.capacity(LineIndex{l});
  }
  return cap;
}

struct Best {
  double lambda = kInf;
  std::vector<bool> side;
};

void consider(Best& best, double cap, double worst, const std::vector<bool>& side) {
  if (!(worst > 0.0)) return;
  const double ratio = cap / worst;
  if (ratio < best.lambda) best = {ratio, side};
}

// Both orientations of a cut.
void considerCut(const Network& network, Best& best, const std::vector<bool>& side) {
  const double cap = crossingCapacity(network, side);
  consider(best, cap, worstImbalance(network, side), side);
  std::vector<bool> other(side.size());
  for (std::size_t k = 0; k < side.size(); ++k) other[k] = !side[k];
  consider(best, cap, worstImbalance(network, other), other);
}

// The buses on `from`'s side of a tree line.
std::vector<bool> treeSide(const Network& network, LineIndex cut) {
  std::vector<bool> side(network.numBuses(), false);
  std::vector<BusIndex> stack{network.line(cut).from};
  side[stack.back().value()] = true;
  while (!stack.empty()) {
    const BusIndex b = stack.back();
    stack.pop_back();
    for (const Incidence& inc : network.incident(b)) {
      if (inc.line == cut || side[inc.neighbor.value()]) continue;
      side[inc.neighbor.value()] = true;
      stack.push_back(inc.neighbor);
    }
  }
  return side;
}

}  // namespace

Injections cutCorner(const Network& network, const std::vector<bool>& side) {
  Injections x{std::vector<double>(network.numBuses(), 0.0), std::vector<double>(network.numBuses(), 0.0)};
  for (std::size_t k = 0; k < network.numBuses(); ++k) {
    const Bus& bus = network.bus(BusIndex{k});
    if (bus.kind == BusKind::Infinite) continue;
    x.pref[k] = side[k] ? bus.pg_max : bus.pg_min;
    x.pload[k] = side[k] ? 0.0 : bus.pl_max;
  }
  return x;
}

// Theorem 3.1, Def. 3.5: Delta P_C = sum over C of a_k, a_k = s_k - D_k dw_COM (SPEC §4), linear
// in s; its maximum over the box takes each s_k at the end its coefficient's sign picks.
double worstImbalance(const Network& network, const std::vector<bool>& side) {
  const std::optional<BusIndex> grid = network.infiniteBus();
  double share = 0.0;  // the part of a unit of sum s that lands in C through the frequency shift
  if (grid) {
    share = side[grid->value()] ? 1.0 : 0.0;  // the grid absorbs the imbalance
  } else {
    double total = 0.0, inside = 0.0;
    for (std::size_t k = 0; k < network.numBuses(); ++k) {
      const double d = damping(network.bus(BusIndex{k}));
      total += d;
      if (side[k]) inside += d;
    }
    share = inside / total;
  }
  double worst = 0.0;
  for (std::size_t k = 0; k < network.numBuses(); ++k) {
    const Bus& bus = network.bus(BusIndex{k});
    if (bus.kind == BusKind::Infinite) continue;
    const double c = (side[k] ? 1.0 : 0.0) - share;
    worst += std::max(c * (bus.pg_min - bus.pl_max), c * bus.pg_max);
  }
  return worst;
}

// Theorem 3.1 minimized over the range box (docs/audit.md §4).
RangeLoadability rangeLoadability(const Network& network, double lower_bound, const RangeLoadabilityOptions& options) {
  RangeLoadability result;
  const std::size_t n = network.numBuses();
  const auto evaluate = [&](const std::vector<bool>& side) {
    const Injections corner = cutCorner(network, side);
    CutCheck check = checkCuts(network, corner);
    ++result.cut_checks;
    return std::pair{corner, std::move(check)};
  };
  const auto keep = [&](Injections corner, const CutCheck& check) {
    if (!check.finite_inputs) return;
    result.available = true;
    if (result.corner.pref.empty() || check.loadability < result.lambda) {
      result.lambda = check.loadability;
      result.critical_cut = check.critical_cut;
      result.corner = std::move(corner);
    }
  };
  const auto finishExact = [&](RangeLoadabilityMethod method) {
    result.method = method;
    result.exact = true;
    result.lambda_lower = result.lambda;
    return result;
  };

  if (network.infiniteBus()) {
    // Each cut C without the grid node has max Delta P_C = sum over C of pg_max (top corner) and
    // max Delta P_{V\C} = -(sum over C of (pg_min - pl_max)) (bottom corner): two checks are exact.
    for (const bool top : {true, false}) {
      auto [corner, check] = evaluate(std::vector<bool>(n, top));
      keep(std::move(corner), check);
    }
    return finishExact(RangeLoadabilityMethod::InfiniteBus);
  }

  Best best;
  RangeLoadabilityMethod method = RangeLoadabilityMethod::Search;
  if (network.isRadial()) {
    for (std::size_t l = 0; l < network.numLines(); ++l) considerCut(network, best, treeSide(network, LineIndex{l}));
    method = RangeLoadabilityMethod::Tree;
  } else if (n <= options.enumeration_buses && n >= 2) {
    std::vector<bool> side(n);
    const std::uint64_t count = std::uint64_t{1} << (n - 1);
    for (std::uint64_t mask = 1; mask < count; ++mask) {  // bus n-1 always outside: each cut once
      for (std::size_t k = 0; k < n; ++k) side[k] = ((mask >> k) & 1U) != 0;
      considerCut(network, best, side);
    }
    method = RangeLoadabilityMethod::Enumeration;
  }
  if (method != RangeLoadabilityMethod::Search) {
    if (best.side.empty()) best.side.assign(n, true);  // no cut carries an imbalance
    auto [corner, check] = evaluate(best.side);
    keep(std::move(corner), check);
    return finishExact(method);
  }

  // Alternating search: a cut's worst corner, the critical cut there, its worst corner, ...
  std::set<std::vector<bool>> seen;
  for (std::size_t start = 0; start < 2 * n; ++start) {
    std::vector<bool> side(n, start >= n);
    side[start % n] = start < n;
    for (std::size_t round = 0; round < options.search_rounds; ++round) {
      if (!seen.insert(side).second) break;
      auto [corner, check] = evaluate(side);
      if (!check.finite_inputs || !check.critical_cut) {
        keep(std::move(corner), check);
        break;
      }
      std::vector<bool> next(n, false);
      for (const BusIndex b : check.critical_cut->buses) next[b.value()] = true;
      keep(std::move(corner), check);
      side = std::move(next);
    }
  }
  result.method = RangeLoadabilityMethod::Search;
  result.lambda_lower = std::min(std::max(lower_bound, 0.0), result.lambda);
  result.exact = result.lambda_lower >= result.lambda * (1.0 - 1e-9);
  return result;
}

}  // namespace cedplan
