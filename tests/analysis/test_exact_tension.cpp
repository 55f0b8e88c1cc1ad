// Exact tension bounds (Lemma 6.1 solved as one LP per side, docs/lp-method.md): hand-worked
// cases, never looser than eqs. (144)-(145), and valid at sampled operating points.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "cedplan/analysis/exact_tension.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/tension.hpp"
#include "support/example_networks.hpp"
#include "support/flow_oracle.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSlack = 1e-9;  // rad/s, relative to 1 + |tau|

FlowRelaxationOptions rowsOption(bool capacity_rows) {
  FlowRelaxationOptions options;
  options.capacity_rows = capacity_rows;
  return options;
}

KeyLineSet keys(const Network& net, std::initializer_list<const char*> ids) {
  KeyLineSet set(net.numLines());
  for (const char* id : ids) set.insert(lineId(net, id));
  return set;
}

bool notAbove(double a, double b) { return b == kInf || a <= b + kSlack * (1.0 + std::abs(b)); }
bool notBelow(double a, double b) { return b == -kInf || a >= b - kSlack * (1.0 + std::abs(b)); }

// Tension of key line (k, m) at inputs s_in (P_Ref - P0_L at k and m) and relaxation flows f
// (Lemma 6.1's expression; x/D is 0 at an infinite bus).
double tensionAt(const Network& net, LineIndex line, BusIndex k, double s_in_k, double s_in_m,
                 const std::vector<double>& flows) {
  const BusIndex m = net.otherEnd(line, k);
  const auto outflow = [&](BusIndex a) {
    double sum = 0.0;
    for (const Incidence& inc : net.incident(a))
      if (inc.line != line) sum += (net.line(inc.line).from == a ? 1.0 : -1.0) * flows[inc.line.value()];
    return sum;
  };
  const double inv_k = inverseDamping(net.bus(k));
  const double inv_m = inverseDamping(net.bus(m));
  return (inv_k == 0.0 ? 0.0 : (s_in_k - outflow(k)) * inv_k) - (inv_m == 0.0 ? 0.0 : (s_in_m - outflow(m)) * inv_m);
}
}  // namespace

TEST_CASE("six-bus radial, key 3-4: the exact tau equals eq. (144), worked by hand", "[exact-tension]") {
  // All D = 1/R + D' = 10/pi + 0.001. CED at 3, m = 4. Inputs: pg_max(3) - pg_min(4) + pl_max(4)
  // = 1 + 1 + 4 = 6. Flow terms, jointly: max f(1->3) + f(2->3) + f(4->5) + f(4->6) over the
  // relaxation with |f(3-4)| <= 1: each is capped by its leaf (1 each), and all four at once
  // are balanced by f(3->4) = 1 (bus 3 absorbs 2 - 1, bus 4 takes 1 and gives 2 - 1): 4.
  // tau_max = (6 + 4) / D = 3.140606..., the same as eq. (144); tau_min = -tau_max by symmetry.
  const Network net = sixBusRadial();
  const KeyLineSet key = keys(net, {"3-4"});
  const LineIndex line = lineId(net, "3-4");
  const double d = damping(net.bus(busId(net, "3")));
  for (const bool rows : {false, true}) {
    for (const char* ced : {"3", "4"}) {
      INFO("rows " << rows << " CED at " << ced);
      const TensionBounds exact = exactTensionBounds(net, key, line, busId(net, ced), rowsOption(rows));
      CHECK(exact.tau_max == Approx(10.0 / d).epsilon(1e-12));
      CHECK(exact.tau_max == Approx(3.140606).epsilon(1e-6));
      CHECK(exact.tau_min == Approx(-10.0 / d).epsilon(1e-12));
      const TensionBounds sum = tensionBounds(net, boundLineFlows(net, key, BoundMethod::Faithful), line, busId(net, ced));
      CHECK(exact.tau_max == Approx(sum.tau_max).epsilon(1e-12));
      CHECK(exact.tau_min == Approx(sum.tau_min).epsilon(1e-12));
    }
  }
}

TEST_CASE("grid-tied three-bus, key 2-4: tau_max as eq. (144), tau_min tighter, by hand", "[exact-tension]") {
  // CED at 2, m = 4 is the infinite bus, so every m term vanishes. D_2 = 10/pi + 0.001.
  // tau_max = (pg_max(2) + max[f(1->2) + f(3->2)]) / D_2 = (2 + 1 + 0) / D_2, as eq. (144).
  // tau_min = (pg_min(2) - pl_max(2) - max[f(2->1) + f(2->3)]) / D_2. Eq. (144) adds the
  // separate maxima UB(2->1) = 5 and UB(2->3) = 6; jointly KCL at bus 2 gives
  // f(2->1) + f(2->3) = s_2 - f(2->4) <= pg_max(2) + pmax(2-4) = 2 + 3.5 = 5.5 (attained with
  // bus 1 absorbing 5 and bus 3 0.5): tau_min = -13.5 / D_2 instead of -19 / D_2.
  const Network net = gridTied3();
  const KeyLineSet key = keys(net, {"2-4"});
  const LineIndex line = lineId(net, "2-4");
  const BusIndex k = busId(net, "2");
  const double d2 = damping(net.bus(k));
  const TensionBounds sum = tensionBounds(net, boundLineFlows(net, key, BoundMethod::Faithful), line, k);
  CHECK(sum.tau_max == Approx(3.0 / d2).epsilon(1e-12));
  CHECK(sum.tau_min == Approx(-19.0 / d2).epsilon(1e-12));
  for (const bool rows : {false, true}) {
    const TensionBounds exact = exactTensionBounds(net, key, line, k, rowsOption(rows));
    CHECK(exact.tau_max == Approx(3.0 / d2).epsilon(1e-12));
    CHECK(exact.tau_min == Approx(-13.5 / d2).epsilon(1e-12));
    // Eq. (157), asymmetric, 1/D_m = 0: gamma >= D_2 * (-tau_min) / pmax = 13.5 / 3.5 (was 19 / 3.5).
    const TensionBounds used = tighterTension(sum, exact);
    CHECK(requiredGammaMax(net, line, k, Placement::Asymmetric, used) == Approx(13.5 / 3.5).epsilon(1e-12));
    CHECK(requiredGammaMax(net, line, k, Placement::Asymmetric, sum) == Approx(19.0 / 3.5).epsilon(1e-12));
  }
}

TEST_CASE("six-bus meshed, key 4-1: circulations cancel in the exact tau, not in eq. (144)", "[exact-tension]") {
  // m = 4 carries 5-4 and 6-4 of the key-free cycle 4-5-6. Without the capacity rows each of
  // their flows is unbounded (a circulation around the cycle), so eq. (144) is infinite; but
  // the tension holds f(4->5) + f(4->6), on which a circulation 4->5->6->4 cancels: finite.
  const Network net = sixBusMeshed();
  const KeyLineSet key = keys(net, {"4-1"});
  const LineIndex line = lineId(net, "4-1");
  const BusIndex k = busId(net, "1");
  const FlowBounds open_bounds = boundLineFlows(net, key, BoundOptions{BoundMethod::Lp, false});
  const TensionBounds open_sum = tensionBounds(net, open_bounds, line, k);
  CHECK(open_sum.tau_max == kInf);
  CHECK(open_sum.tau_min == -kInf);
  const TensionBounds open = exactTensionBounds(net, key, line, k, rowsOption(false));
  CHECK(std::isfinite(open.tau_max));
  CHECK(std::isfinite(open.tau_min));
  // With the rows both are finite and the exact one is still never looser.
  const TensionBounds capped = exactTensionBounds(net, key, line, k, rowsOption(true));
  const TensionBounds sum = tensionBounds(net, boundLineFlows(net, key, BoundMethod::Lp), line, k);
  CHECK(std::isfinite(sum.tau_max));
  CHECK(notAbove(capped.tau_max, sum.tau_max));
  CHECK(notBelow(capped.tau_min, sum.tau_min));
  CHECK(notAbove(capped.tau_max, open.tau_max));
}

TEST_CASE("exact tau is finite on every key line, even without rows; off the key set it may not be", "[exact-tension]") {
  // KCL at k and m turns the flow terms into f(k->m) (1/D_k + 1/D_m) - s_k/D_k + s_m/D_m
  // (actual injections), bounded by pmax and the boxes of k and m when the line is a key line.
  std::mt19937_64 rng(53);
  std::size_t checked = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const Network net = randomNetwork({4 + seed % 8, 2 + seed % 4, 0.2, seed % 3 == 0}, 9500 + seed);
    KeyLineSet key = randomKeySet(net.numLines(), 0.3, rng);
    if (key.empty()) key.insert(LineIndex{0});
    if (boundLineFlows(net, key, BoundOptions{BoundMethod::Lp, false}).status !=
        BoundsStatus::Ok)
      continue;
    std::optional<ExactTension> exact;
    exact.emplace(net, key, rowsOption(false));
    for (const LineIndex line : key.lines()) {
      const BusIndex k = net.bus(net.line(line).from).kind == BusKind::Infinite ? net.line(line).to : net.line(line).from;
      const TensionBounds t = exact->bounds(line, k);
      INFO("seed " << seed << " line " << line.value());
      CHECK(std::isfinite(t.tau_max));
      CHECK(std::isfinite(t.tau_min));
      ++checked;
    }
  }
  CHECK(checked >= 30);
  // Line 6-5 of six-bus meshed outside the key set, no rows: its own flow circulates freely.
  const Network net = sixBusMeshed();
  const TensionBounds off = exactTensionBounds(net, KeyLineSet(net.numLines()), lineId(net, "6-5"), busId(net, "6"),
                                               rowsOption(false));
  CHECK(off.tau_max == kInf);
  CHECK(off.tau_min == -kInf);
}

TEST_CASE("exact tau is never looser than eq. (144)-(145) on random trees and meshes", "[exact-tension][property]") {
  std::mt19937_64 rng(43);
  std::size_t compared = 0;
  std::size_t tighter = 0;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    const std::size_t extra = seed % 2 == 0 ? 0 : 1 + seed % 5;
    const Network net = randomNetwork({3 + seed % 12, extra, 0.2, seed % 4 == 0}, 9100 + seed);
    KeyLineSet key = randomKeySet(net.numLines(), 0.35, rng);
    for (;;) {  // Procedure 5.1 must apply for the comparison with faithful
      const FlowBounds fb = boundLineFlows(net, key, BoundMethod::Faithful);
      if (fb.status == BoundsStatus::Ok) break;
      key.insert(fb.cycle.front());
    }
    if (key.empty()) key.insert(LineIndex{0});
    const FlowBounds faithful = boundLineFlows(net, key, BoundMethod::Faithful);
    for (const bool rows : {false, true}) {
      const std::optional<FlowBounds> lp_bounds =
          boundLineFlows(net, key, BoundOptions{BoundMethod::Lp, rows});
      if (lp_bounds->status != BoundsStatus::Ok) continue;  // no point of the range fits the key limits
      ExactTension exact(net, key, rowsOption(rows));
      for (const LineIndex line : key.lines()) {
        for (const BusIndex k : {net.line(line).from, net.line(line).to}) {
          if (net.bus(k).kind == BusKind::Infinite) continue;
          INFO("seed " << seed << " rows " << rows << " line " << line.value() << " CED end " << k.value());
          const TensionBounds e = exact.bounds(line, k);
          const TensionBounds with_lp = tensionBounds(net, *lp_bounds, line, k);
          const TensionBounds with_faithful = tensionBounds(net, faithful, line, k);
          CHECK(notAbove(e.tau_max, with_lp.tau_max));
          CHECK(notBelow(e.tau_min, with_lp.tau_min));
          CHECK(notAbove(e.tau_max, with_faithful.tau_max));
          CHECK(notBelow(e.tau_min, with_faithful.tau_min));
          CHECK(e.tau_min <= e.tau_max);
          // The reusable model gives what a fresh one gives.
          const TensionBounds once = exactTensionBounds(net, key, line, k, rowsOption(rows));
          CHECK((once.tau_max == e.tau_max || std::abs(once.tau_max - e.tau_max) <= 1e-9 * (1 + std::abs(e.tau_max))));
          CHECK((once.tau_min == e.tau_min || std::abs(once.tau_min - e.tau_min) <= 1e-9 * (1 + std::abs(e.tau_min))));
          tighter += e.tau_max < with_lp.tau_max - 1e-6 || e.tau_min > with_lp.tau_min + 1e-6 ? 1 : 0;
          ++compared;
        }
      }
    }
  }
  INFO("compared " << compared << ", strictly tighter than eq. (144) with lp bounds " << tighter);
  CHECK(compared >= 150);
  CHECK(tighter >= 20);
}

TEST_CASE("exact tau contains the tension of sampled operating points (trees)", "[exact-tension][property]") {
  // Validity: any actual point of the relaxation (balanced injections in the box, tree flows,
  // key lines within pmax, every line within B*V*V) with independent inputs of k and m in their boxes has a tension
  // inside [tau_min, tau_max].
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t points = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const Network net = randomNetwork({3 + seed % 10, 0, 0.2, seed % 3 == 0}, 9900 + seed);
    const KeyLineSet key = randomKeySet(net.numLines(), 0.5, rng);
    if (key.empty()) continue;
    if (boundLineFlows(net, key, BoundMethod::Lp).status != BoundsStatus::Ok) continue;
    std::optional<ExactTension> exact;
    exact.emplace(net, key);
    for (int trial = 0; trial < 200; ++trial) {
      const auto injection = sampleBalancedInjections(net, rng);
      if (!injection) continue;
      const std::vector<double> flows = treeFlows(net, *injection);
      bool respects = true;
      for (const LineIndex l : key.lines()) respects = respects && std::abs(flows[l.value()]) <= net.line(l).pmax;
      for (std::size_t l = 0; l < net.numLines(); ++l)  // physical flows never exceed B*V*V
        respects = respects && std::abs(flows[l]) <= net.capacity(LineIndex{l});
      if (!respects) continue;
      for (const LineIndex line : key.lines()) {
        const BusIndex k = net.line(line).from;
        if (net.bus(k).kind == BusKind::Infinite) continue;
        const BusIndex m = net.otherEnd(line, k);
        const auto input = [&](BusIndex b) {
          const Bus& bus = net.bus(b);
          if (bus.kind == BusKind::Infinite) return 0.0;
          return bus.pg_min + (bus.pg_max - bus.pg_min) * unit(rng) - bus.pl_max * unit(rng);
        };
        const double tau = tensionAt(net, line, k, input(k), input(m), flows);
        const TensionBounds t = exact->bounds(line, k);
        INFO("seed " << seed << " line " << line.value());
        CHECK(tau <= t.tau_max + 1e-9 * (1 + std::abs(tau)));
        CHECK(tau >= t.tau_min - 1e-9 * (1 + std::abs(tau)));
        ++points;
      }
    }
  }
  CHECK(points >= 1000);
}
