// --method kvl (docs/lp-method.md §4): the flow relaxation of lp plus the angle law, tightened
// to a fixpoint from the cohesive region. Checked against independent methods: the nonlinear
// power flow (findEquilibrium's Newton) at many range points, lp (never looser), Procedure 5.1
// on trees (equal), and itself (monotone in the key set); the sine hull's cuts against sin
// itself, and the cycle lines against bridge-by-removal.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <random>

#include "analysis/cycle_lines.hpp"
#include "analysis/sine_hull.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

constexpr double kPi = std::numbers::pi;
// p.u. of flow: a physical flow may exceed a bound by the Newton residual (1e-10) and the LP
// tolerance (1e-10), never more.
constexpr double kFlowSlack = 1e-7;

BoundOptions method(BoundMethod m) { return BoundOptions{m, true}; }

KeyLineSet randomKeys(const Network& net, std::mt19937_64& rng, double share) {
  KeyLineSet key(net.numLines());
  std::bernoulli_distribution pick(share);
  for (std::size_t l = 0; l < net.numLines(); ++l)
    if (pick(rng)) key.insert(LineIndex{l});
  return key;
}

// Net injection box of a bus, s = P_G − P_L (none at an infinite bus: it balances the rest).
double boxLow(const Bus& b) { return b.pg_min - b.pl_max; }
double boxHigh(const Bus& b) { return b.pg_max; }

// A balanced point of the range from a raw draw s (one value per bus inside its box): without
// an infinite bus the surplus is removed in proportion to each bus's room toward the other end.
Injections balanced(const Network& net, std::vector<double> s) {
  const std::size_t n = net.numBuses();
  if (!net.infiniteBus()) {
    double total = 0.0, room = 0.0;
    for (std::size_t b = 0; b < n; ++b) total += s[b];
    for (std::size_t b = 0; b < n; ++b) {
      const Bus& bus = net.bus(BusIndex{b});
      room += total > 0 ? s[b] - boxLow(bus) : boxHigh(bus) - s[b];
    }
    const double lambda = room > 0 ? std::abs(total) / room : 0.0;
    for (std::size_t b = 0; b < n; ++b) {
      const Bus& bus = net.bus(BusIndex{b});
      s[b] -= total > 0 ? lambda * (s[b] - boxLow(bus)) : -lambda * (boxHigh(bus) - s[b]);
    }
  }
  Injections x;
  x.pref.assign(n, 0.0);
  x.pload.assign(n, 0.0);
  for (std::size_t b = 0; b < n; ++b) {
    const Bus& bus = net.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    const double pg = std::clamp(s[b], bus.pg_min, bus.pg_max);
    x.pref[b] = pg;
    x.pload[b] = std::max(0.0, pg - s[b]);
  }
  return x;
}

// Range points: half uniform in the box, half at random corners (both then balanced).
Injections rangePoint(const Network& net, std::mt19937_64& rng, bool corner) {
  std::vector<double> s(net.numBuses(), 0.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const Bus& bus = net.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    const double t = corner ? (u(rng) < 0.5 ? 0.0 : 1.0) : u(rng);
    s[b] = boxLow(bus) + t * (boxHigh(bus) - boxLow(bus));
  }
  return balanced(net, std::move(s));
}

// Flows C sin(θ) of a converged (cohesive) equilibrium.
std::vector<double> flowsOf(const Network& net, const Equilibrium& eq) {
  std::vector<double> f(net.numLines());
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    f[l] = net.capacity(LineIndex{l}) * std::sin(eq.angles[line.from.value()] - eq.angles[line.to.value()]);
  }
  return f;
}

// True when removing line l disconnects its ends (breadth-first search without it).
bool isBridgeByRemoval(const Network& net, std::size_t removed) {
  const Line& cut = net.line(LineIndex{removed});
  std::vector<bool> seen(net.numBuses(), false);
  std::queue<std::size_t> todo;
  todo.push(cut.from.value());
  seen[cut.from.value()] = true;
  while (!todo.empty()) {
    const std::size_t b = todo.front();
    todo.pop();
    for (const Incidence& inc : net.incident(BusIndex{b})) {
      if (inc.line.value() == removed || seen[inc.neighbor.value()]) continue;
      seen[inc.neighbor.value()] = true;
      todo.push(inc.neighbor.value());
    }
  }
  return !seen[cut.to.value()];
}

Network randomMesh(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  GeneratorOptions g;
  g.num_buses = 6 + rng() % 7;
  g.extra_lines = 1 + rng() % 4;
  g.with_infinite_bus = rng() % 3 == 0;
  return randomNetwork(g, seed);
}

}  // namespace

TEST_CASE("sine hull: every slab contains the arc over its domain, is attained, and shrinks with it", "[analysis][kvl]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> end(-kPi / 2, kPi / 2), share(0.0, 1.0);
  constexpr int kSamples = 2000;
  for (int trial = 0; trial < 400; ++trial) {
    double lo = end(rng), hi = end(rng);
    if (lo > hi) std::swap(lo, hi);
    const detail::SineHullSlabs slabs = detail::sineHullSlabs(lo, hi);
    // A nested domain: its slabs lie within these (a max over a smaller set).
    const double inner_lo = lo + (hi - lo) * share(rng) / 2, inner_hi = hi - (hi - lo) * share(rng) / 2;
    const detail::SineHullSlabs inner = detail::sineHullSlabs(inner_lo, inner_hi);
    for (std::size_t k = 0; k < detail::kSineHullSlopes; ++k) {
      const double a = detail::sineHullSlope(k);
      double sampled_min = std::numeric_limits<double>::infinity(), sampled_max = -sampled_min;
      for (int i = 0; i <= kSamples; ++i) {
        const double theta = lo + (hi - lo) * i / kSamples;
        const double g = std::sin(theta) - a * theta;
        CHECK(g >= slabs[k].lower);
        CHECK(g <= slabs[k].upper);
        sampled_min = std::min(sampled_min, g);
        sampled_max = std::max(sampled_max, g);
      }
      // Attained: a grid of step h <= π/2000 misses an extremum of g (|g''| <= 1) by at most h²/8.
      CHECK(slabs[k].upper - sampled_max <= 1e-6);
      CHECK(sampled_min - slabs[k].lower <= 1e-6);
      CHECK(inner[k].lower >= slabs[k].lower);
      CHECK(inner[k].upper <= slabs[k].upper);
    }
  }
  // By hand on the cohesive region [−π/2, π/2]: slope 1 (the tangent at 0) gives sin θ − θ
  // within ±(π/2 − 1); slope cos(π/4) has its maximum at θ = π/4 (sin = cos there), where
  // sin θ − cos(π/4)·θ = (√2/2)(1 − π/4) ≈ 0.1517, above its value −1 + (√2/2)(π/2) ≈ 0.1107 at −π/2.
  const detail::SineHullSlabs cohesive = detail::sineHullSlabs(-kPi / 2, kPi / 2);
  CHECK(detail::sineHullSlope(0) == 1.0);
  CHECK(cohesive[0].upper == Approx(kPi / 2 - 1).margin(1e-11));
  CHECK(cohesive[0].lower == Approx(1 - kPi / 2).margin(1e-11));
  bool quarter = false;  // the grid t_k = k·(π/2)/K has π/4 for every even K
  for (std::size_t k = 0; k < detail::kSineHullSlopes; ++k) {
    if (std::abs(detail::sineHullSlope(k) - std::sqrt(0.5)) > 1e-12) continue;
    quarter = true;
    CHECK(cohesive[k].upper == Approx(std::sqrt(0.5) * (1 - kPi / 4)).margin(1e-11));
    CHECK(cohesive[k].lower == Approx(-std::sqrt(0.5) * (1 - kPi / 4)).margin(1e-11));
  }
  CHECK(quarter);
}

TEST_CASE("cycle lines: a line is off every cycle exactly when removing it disconnects its ends", "[analysis][kvl]") {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Network net = randomMesh(seed);
    const std::vector<bool> on_cycle = detail::linesOnCycles(net);
    for (std::size_t l = 0; l < net.numLines(); ++l) CHECK(on_cycle[l] == !isBridgeByRemoval(net, l));
  }
}

TEST_CASE("kvl: equal to lp and to Procedure 5.1 on trees", "[analysis][kvl]") {
  std::mt19937_64 rng(11);
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    GeneratorOptions g;
    g.num_buses = 5 + seed % 8;
    g.with_infinite_bus = seed % 4 == 0;
    const Network net = randomNetwork(g, seed);
    for (int k = 0; k < 3; ++k) {
      const KeyLineSet key = k == 0 ? KeyLineSet(net.numLines()) : randomKeys(net, rng, 0.3);
      const FlowBounds kvl = boundLineFlows(net, key, method(BoundMethod::Kvl));
      const FlowBounds lp = boundLineFlows(net, key, method(BoundMethod::Lp));
      REQUIRE(kvl.status == lp.status);
      if (kvl.status != BoundsStatus::Ok) continue;
      CHECK(kvl.satisficing == lp.satisficing);
      for (std::size_t l = 0; l < net.numLines(); ++l) {
        CHECK(kvl.lines[l].ub == Approx(lp.lines[l].ub).margin(1e-9));
        CHECK(kvl.lines[l].lb == Approx(lp.lines[l].lb).margin(1e-9));
      }
    }
    // Key-free and without capacity rows: Procedure 5.1's value (docs/lp-method.md §2).
    const KeyLineSet none(net.numLines());
    const FlowBounds kvl = boundLineFlows(net, none, BoundOptions{BoundMethod::Kvl, false});
    const FlowBounds faithful = boundLineFlows(net, none, BoundMethod::Faithful);
    REQUIRE(faithful.status == BoundsStatus::Ok);
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      if (std::isinf(faithful.lines[l].ub)) {
        CHECK(std::isinf(kvl.lines[l].ub));
      } else {
        CHECK(kvl.lines[l].ub == Approx(faithful.lines[l].ub).margin(1e-9));
      }
      if (std::isinf(faithful.lines[l].lb)) {
        CHECK(std::isinf(kvl.lines[l].lb));
      } else {
        CHECK(kvl.lines[l].lb == Approx(faithful.lines[l].lb).margin(1e-9));
      }
    }
  }
}

TEST_CASE("kvl: never looser than lp and monotone in the key set, on random meshes", "[analysis][kvl]") {
  std::mt19937_64 rng(5);
  std::size_t strictly_tighter = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Network net = randomMesh(seed);
    KeyLineSet key = randomKeys(net, rng, 0.15);
    const FlowBounds kvl = boundLineFlows(net, key, method(BoundMethod::Kvl));
    const FlowBounds lp = boundLineFlows(net, key, method(BoundMethod::Lp));
    if (lp.status == BoundsStatus::Infeasible) {
      CHECK(kvl.status == BoundsStatus::Infeasible);
      continue;
    }
    REQUIRE(lp.status == BoundsStatus::Ok);
    if (kvl.status == BoundsStatus::Infeasible) continue;  // the angle law can empty what lp cannot
    REQUIRE(kvl.status == BoundsStatus::Ok);
    CHECK((!lp.satisficing || kvl.satisficing));
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      CHECK(kvl.lines[l].ub <= lp.lines[l].ub + 1e-9);
      CHECK(kvl.lines[l].lb >= lp.lines[l].lb - 1e-9);
      if (kvl.lines[l].ub < lp.lines[l].ub - 1e-6) ++strictly_tighter;
    }
    // One more key line: every bound stays or shrinks (up to the fixpoint's stopping tolerance).
    std::vector<std::size_t> free;
    for (std::size_t l = 0; l < net.numLines(); ++l)
      if (!key.contains(LineIndex{l})) free.push_back(l);
    if (free.empty()) continue;
    KeyLineSet more = key;
    more.insert(LineIndex{free[rng() % free.size()]});
    const FlowBounds tighter = boundLineFlows(net, more, method(BoundMethod::Kvl));
    if (tighter.status != BoundsStatus::Ok) continue;
    CHECK((!kvl.satisficing || tighter.satisficing));
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      const double c = net.capacity(LineIndex{l});
      // The sweeps stop when no domain end moves by 1e-5 rad, so two fixpoints may differ by
      // about that share of C (measured: below 1e-6 C with one block, 1e-6 C with two).
      CHECK(tighter.lines[l].ub <= kvl.lines[l].ub + 1e-5 * c);
      CHECK(tighter.lines[l].lb >= kvl.lines[l].lb - 1e-5 * c);
    }
    CHECK(FlowBoundEvaluator(net, method(BoundMethod::Kvl)).isSatisficing(key) == kvl.satisficing);
  }
  CHECK(strictly_tighter > 20);  // the angle law does bite on meshes
}

TEST_CASE("kvl: every cohesive equilibrium of the range lies inside the bounds, on random meshes", "[analysis][kvl]") {
  std::mt19937_64 rng(3);
  std::size_t equilibria = 0, extremes = 0;
  double worst_gap = 0.0;  // how far below its bound the best equilibrium found stays, share of C
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Network net = randomMesh(seed);
    // Key lines: the states the bounds cover keep them within pmax (Lemma 6.2); equilibria
    // beyond are not covered and are skipped.
    const KeyLineSet key = seed % 2 == 0 ? KeyLineSet(net.numLines()) : randomKeys(net, rng, 0.2);
    const FlowBounds kvl = boundLineFlows(net, key, method(BoundMethod::Kvl));
    if (kvl.status != BoundsStatus::Ok) continue;
    std::vector<double> best(net.numLines(), 0.0);  // largest |f| over the equilibria, per line
    const auto check = [&](const Injections& x) {
      const Equilibrium eq = findEquilibrium(net, {}, x);
      if (!eq.converged()) return false;
      const std::vector<double> f = flowsOf(net, eq);
      for (std::size_t l = 0; l < net.numLines(); ++l)
        if (key.contains(LineIndex{l}) && std::abs(f[l]) > net.line(LineIndex{l}).pmax) return false;
      for (std::size_t l = 0; l < net.numLines(); ++l) {
        INFO("seed " << seed << " line " << net.line(LineIndex{l}).id << " flow " << f[l]);
        CHECK(f[l] <= kvl.lines[l].ub + kFlowSlack);
        CHECK(f[l] >= kvl.lines[l].lb - kFlowSlack);
        best[l] = std::max(best[l], std::max(f[l] / std::max(kvl.lines[l].ub, 1e-12), 0.0));
      }
      return true;
    };
    for (int i = 0; i < 120; ++i) equilibria += check(rangePoint(net, rng, i % 2 == 1)) ? 1 : 0;
    // The points where the relaxation attains each bound: the likeliest to reach it.
    FlowRelaxationOptions options;
    options.angle_law = true;
    options.angle_domains = kvl.angle_domains;
    FlowRelaxation relaxation(net, key, options);
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      for (const int sense : {+1, -1}) {
        const FlowExtreme e = relaxation.extremeFlow(LineIndex{l}, sense);
        if (e.status == LpStatus::Optimal && check(e.point)) ++extremes;
      }
    }
    for (std::size_t l = 0; l < net.numLines(); ++l)
      if (kvl.lines[l].ub > 0) worst_gap = std::max(worst_gap, 1.0 - best[l]);
  }
  INFO("equilibria " << equilibria << ", at the relaxation's extremes " << extremes << ", worst gap " << worst_gap);
  CHECK(equilibria > 2000);  // not vacuous: most range points have a cohesive equilibrium
  CHECK(extremes > 200);
}


TEST_CASE("kvl: one thread and two give the same bounds, bit for bit, and the same satisficing verdicts",
          "[analysis][kvl]") {
  std::mt19937_64 rng(23);
  std::size_t compared = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Network net = randomMesh(seed);
    const KeyLineSet key = randomKeys(net, rng, 0.2);
    BoundOptions one = method(BoundMethod::Kvl), two = method(BoundMethod::Kvl);
    one.threads = 1;
    two.threads = 2;
    FlowBoundEvaluator sequential(net, one), parallel(net, two);
    const FlowBounds a = sequential.bounds(key), b = parallel.bounds(key);
    REQUIRE(a.status == b.status);
    if (a.status != BoundsStatus::Ok) continue;
    CHECK(a.sweeps == b.sweeps);
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      CHECK(a.lines[l].ub == b.lines[l].ub);
      CHECK(a.lines[l].lb == b.lines[l].lb);
      CHECK(a.angle_domains[l].lower == b.angle_domains[l].lower);
      CHECK(a.angle_domains[l].upper == b.angle_domains[l].upper);
    }
    CHECK(sequential.isSatisficing(key) == parallel.isSatisficing(key));
    ++compared;
  }
  CHECK(compared >= 15);
}
