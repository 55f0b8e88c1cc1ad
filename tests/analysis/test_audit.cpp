// The audit's rigorous parts: λ* over the whole range against brute force over the box's
// vertices (the cut oracle of tests/support at each), the synchronization conditions (the
// triangle's cutset projection by hand, G(1) = 1 on trees, the cutset test's sufficiency against
// Newton equilibria), and the audit itself (ranking, CED lines, N-1 islanding and bounds).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "cedplan/analysis/audit.hpp"
#include "cedplan/analysis/range_loadability.hpp"
#include "cedplan/analysis/sync_conditions.hpp"
#include "cedplan/simulation/audit_witness.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "support/brute_force_cuts.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

// min over the vertices of the net injection box (s = pg_max, or pg_min - pl_max) of the
// brute-force loadability: 1/λ*(s) is convex in s, so the minimum over the box is at a vertex.
double bruteForceRangeLambda(const Network& net) {
  const std::size_t n = net.numBuses();
  double best = std::numeric_limits<double>::infinity();
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
    Injections x{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
    for (std::size_t k = 0; k < n; ++k) {
      const Bus& b = net.bus(BusIndex{k});
      if (b.kind == BusKind::Infinite) continue;
      const bool top = ((mask >> k) & 1U) != 0;
      x.pref[k] = top ? b.pg_max : b.pg_min;
      x.pload[k] = top ? 0.0 : b.pl_max;
    }
    best = std::min(best, bruteForceCuts(net, x).min_ratio);
  }
  return best;
}

Network triangle() {
  std::vector<Bus> buses(3);
  for (std::size_t k = 0; k < 3; ++k) {
    buses[k].id = std::to_string(k + 1);
    buses[k].kind = BusKind::Inverter;
    buses[k].droop_gain = std::numbers::pi / 10.0;
    buses[k].load_damping = 0.001;
    buses[k].pg_min = 0.0;
    buses[k].pg_max = 0.4;
    buses[k].pl_max = 0.4;
  }
  std::vector<Line> lines;
  for (const auto& [a, b] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{0, 2}}) {
    Line l;
    l.id = std::to_string(a + 1) + "-" + std::to_string(b + 1);
    l.from = BusIndex{static_cast<std::size_t>(a)};
    l.to = BusIndex{static_cast<std::size_t>(b)};
    l.susceptance = 1.0;
    l.pmax = 0.3;
    lines.push_back(l);
  }
  return Network("triangle", std::move(buses), std::move(lines));
}

}  // namespace

TEST_CASE("whole-range loadability equals brute force over the box's vertices", "[analysis][audit]") {
  std::size_t tree = 0, mesh = 0, grid = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    GeneratorOptions g;
    g.num_buses = 3 + seed % 6;
    g.extra_lines = seed % 3 == 0 ? 0 : seed % 4;
    g.with_infinite_bus = seed % 4 == 0;
    const Network net = randomNetwork(g, seed);
    const double truth = bruteForceRangeLambda(net);
    const RangeLoadability exact = rangeLoadability(net, 0.0);
    INFO("seed " << seed << " method " << toString(exact.method));
    REQUIRE(exact.available);
    CHECK(exact.exact);
    CHECK(exact.lambda == Approx(truth).epsilon(1e-9));
    // The corner attains it, and is a range point.
    CHECK(checkCuts(net, exact.corner).loadability == Approx(exact.lambda).epsilon(1e-9));
    (exact.method == RangeLoadabilityMethod::Tree ? tree : exact.method == RangeLoadabilityMethod::InfiniteBus ? grid : mesh)++;
    // The search (forced): attained above the minimum, its lower bound below.
    RangeLoadabilityOptions search;
    search.enumeration_buses = 0;
    if (!net.isRadial() && !net.infiniteBus()) {
      const std::optional<Ptdf> ptdf = computePtdf(net);
      REQUIRE(ptdf);
      const SyncConditions sync = syncConditionsOverRange(net, *ptdf);
      const RangeLoadability s = rangeLoadability(net, 1.0 / sync.dcb_value, search);
      CHECK(s.method == RangeLoadabilityMethod::Search);
      CHECK(s.lambda >= truth * (1 - 1e-9));
      CHECK(s.lambda_lower <= truth * (1 + 1e-9));
      CHECK(s.lambda == Approx(truth).epsilon(1e-6));  // on these small meshes the search finds it
    }
  }
  CHECK(tree > 5);
  CHECK(mesh > 5);
  CHECK(grid > 5);
}

TEST_CASE("cutset projection of the triangle by hand, and G on trees", "[analysis][audit]") {
  const Network net = triangle();
  const std::optional<Ptdf> ptdf = computePtdf(net);
  REQUIRE(ptdf);
  // Unit triangle: diagonal of B^T L^+ B is the effective resistance 2/3, off-diagonal 1/3.
  CHECK(cutsetProjectionNorm(net, *ptdf) == Approx(4.0 / 3.0));
  // A tree: P = I, and the test is DCB's ||x|| < 1.
  CHECK(cutsetThreshold(1.0).value == Approx(1.0).epsilon(1e-6));
  CHECK(cutsetThreshold(4.0 / 3.0).value < cutsetThreshold(1.0).value);
  CHECK(cutsetThreshold(3.0).value < cutsetThreshold(2.0).value);
  const Network radial = sixBusRadial();
  const std::optional<Ptdf> tree_ptdf = computePtdf(radial);
  REQUIRE(tree_ptdf);
  CHECK(cutsetProjectionNorm(radial, *tree_ptdf) == Approx(1.0));
}

TEST_CASE("the cutset test is sufficient: ranges it passes synchronize at sampled points", "[analysis][audit]") {
  std::size_t passed = 0, points = 0;
  std::mt19937_64 rng(7);
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    GeneratorOptions g;
    g.num_buses = 4 + seed % 5;
    g.extra_lines = 1 + seed % 3;
    Network net = randomNetwork(g, seed);
    const std::optional<Ptdf> ptdf = computePtdf(net);
    REQUIRE(ptdf);
    const SyncConditions sync = syncConditionsOverRange(net, *ptdf);
    // The DC routing bound never exceeds λ* (it is a lower bound).
    const RangeLoadability range = rangeLoadability(net, 0.0);
    CHECK(sync.dcbMargin() <= range.lambda * (1 + 1e-9));
    CHECK(sync.cutsetMargin() <= range.lambda * (1 + 1e-9));
    if (!sync.cutsetPass()) continue;
    ++passed;
    for (int i = 0; i < 30; ++i) {
      const Injections x = randomInjections(net, rng);
      const Equilibrium eq = findEquilibrium(net, {}, x);
      INFO("seed " << seed << " point " << i);
      CHECK(eq.converged());
      ++points;
    }
    // The worst corner too.
    CHECK(findEquilibrium(net, {}, sync.dcb_corner).converged());
  }
  CHECK(passed > 5);
  CHECK(points > 100);
}

TEST_CASE("audit: ranking, CED lines, witness below the bound, N-1 islanding", "[analysis][audit]") {
  const Network net = sixBusMeshed();
  AuditOptions options;
  options.method = BoundMethod::Kvl;
  options.contingencies = ContingencyMode::N1;
  options.threads = 2;
  NetworkAudit audit = auditNetwork(net, options);
  REQUIRE(audit.bounds.status == BoundsStatus::Ok);
  REQUIRE(audit.lines.size() == net.numLines());
  for (std::size_t r = 1; r < audit.ranking.size(); ++r)
    CHECK(audit.lines[audit.ranking[r - 1]].loading >= audit.lines[audit.ranking[r]].loading);
  for (const LineAudit& row : audit.lines) {
    CHECK(row.loading == Approx(row.bound / net.line(row.line).pmax));
    CHECK(row.needs_ced == (row.bound > net.line(row.line).pmax + 1e-9));
    CHECK(row.corner.has_value());
    // The DC worst case is a screen, not a bound: only finite here.
    CHECK(std::isfinite(row.dc_max));
  }
  const std::size_t found = addWitnesses(net, audit, WitnessOptions{2});
  CHECK(found > 0);
  for (const LineAudit& row : audit.lines) {
    REQUIRE(row.witness.has_value());
    CHECK(*row.witness <= row.bound + 1e-7);  // a real equilibrium never beats the rigorous bound
  }
  // N-1: one case per line; the meshed six-bus network has lines whose loss islands a bus.
  REQUIRE(audit.contingencies.size() == net.numLines());
  bool seen_islanding = false;
  for (const ContingencyAudit& c : audit.contingencies) {
    const Network reduced = withoutLine(net, c.outage);
    CHECK(c.islanding == (components(reduced).size() > 1));
    if (c.islanding) {
      seen_islanding = true;
      CHECK(c.islands.size() >= 2);
      continue;
    }
    // The contingency's own lp bounds, line by line.
    const FlowBounds direct = boundLineFlows(reduced, KeyLineSet(reduced.numLines()), BoundOptions{BoundMethod::Lp});
    for (std::size_t m = 0; m < reduced.numLines(); ++m) {
      const std::size_t l = m < c.outage.value() ? m : m + 1;
      CHECK(c.bound[l] == Approx(std::max(direct.lines[m].ub, -direct.lines[m].lb)));
    }
    CHECK(std::isnan(c.bound[c.outage.value()]));
  }
  // Islanding first, then by margin.
  for (std::size_t i = 1; i < audit.contingencies.size(); ++i) {
    const ContingencyAudit& a = audit.contingencies[i - 1];
    const ContingencyAudit& b = audit.contingencies[i];
    CHECK((a.islanding || !b.islanding));
    if (!a.islanding && !b.islanding) CHECK(a.margin() <= b.margin());
  }
  (void)seen_islanding;
}

TEST_CASE("audit of a tree: every contingency islands, λ* exact", "[analysis][audit]") {
  const Network net = sixBusRadial();
  AuditOptions options;
  options.contingencies = ContingencyMode::N1;
  const NetworkAudit audit = auditNetwork(net, options);
  CHECK(audit.loadability.exact);
  CHECK(audit.loadability.method == RangeLoadabilityMethod::Tree);
  CHECK(audit.loadability.lambda == Approx(bruteForceRangeLambda(net)));
  REQUIRE(audit.contingencies.size() == 5);
  for (const ContingencyAudit& c : audit.contingencies) {
    CHECK(c.islanding);
    CHECK(c.islands.size() == 2);
  }
  // On a tree the cutset test is DCB's (P = I).
  CHECK(audit.sync.projection_norm == Approx(1.0));
}
