// The LP flow relaxation (CLP) against Procedure 5.1 and against exact tree flows.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/analysis/range_points.hpp"
#include "support/example_networks.hpp"
#include "support/flow_oracle.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using cedplan::testing::lineId;

namespace {

void requireInBoxAndBalanced(const Network& net, const Injections& x, double tol) {
  double imbalance = 0.0;
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const Bus& bus = net.bus(BusIndex{b});
    imbalance += x.pref[b] - x.pload[b];
    if (bus.kind == BusKind::Infinite) continue;
    CHECK(x.pref[b] >= bus.pg_min - tol);
    CHECK(x.pref[b] <= bus.pg_max + tol);
    CHECK(x.pload[b] >= -tol);
    CHECK(x.pload[b] <= bus.pl_max + tol);
  }
  if (!net.infiniteBus()) CHECK(std::abs(imbalance) <= tol);
}

FlowRelaxationOptions withoutCapacityRows() {
  FlowRelaxationOptions options;
  options.capacity_rows = false;
  return options;
}

std::vector<double> netInjections(const Injections& x) {
  std::vector<double> s(x.pref.size());
  for (std::size_t b = 0; b < s.size(); ++b) s[b] = x.pref[b] - x.pload[b];
  return s;
}

}  // namespace

TEST_CASE("LP extremes on the six-bus radial tree equal Table 5.2 without capacity rows", "[lp]") {
  const Network net = cedplan::testing::sixBusRadial();
  FlowRelaxation lp(net, KeyLineSet(net.numLines()), withoutCapacityRows());
  // Table 5.2: ub/lb per line.
  const std::vector<std::pair<const char*, std::pair<double, double>>> table{
      {"1-3", {1.0, -1.0}}, {"2-3", {1.0, -1.0}}, {"3-4", {3.0, -3.0}}, {"4-5", {1.0, -1.0}}, {"4-6", {1.0, -1.0}}};
  for (const auto& [id, bounds] : table) {
    const FlowExtreme hi = lp.extremeFlow(lineId(net, id), +1);
    const FlowExtreme lo = lp.extremeFlow(lineId(net, id), -1);
    REQUIRE(hi.status == LpStatus::Optimal);
    REQUIRE(lo.status == LpStatus::Optimal);
    CHECK(hi.value == Approx(bounds.first).epsilon(1e-9));
    CHECK(lo.value == Approx(bounds.second).epsilon(1e-9));
  }
}

TEST_CASE("LP equals Procedure 5.1 on key-free random trees; its points reproduce its flows", "[lp][property]") {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    cedplan::testing::GeneratorOptions options;
    options.num_buses = 3 + seed % 9;
    options.with_infinite_bus = seed % 4 == 0;
    const Network net = cedplan::testing::randomNetwork(options, seed);
    const KeyLineSet none(net.numLines());
    const FlowBounds bounds = boundLineFlows(net, none, BoundMethod::Faithful);
    REQUIRE(bounds.status == BoundsStatus::Ok);
    FlowRelaxation lp(net, none, withoutCapacityRows());
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      for (const int sense : {+1, -1}) {
        const FlowExtreme e = lp.extremeFlow(LineIndex{l}, sense);
        const double expected = sense > 0 ? bounds.lines[l].ub : bounds.lines[l].lb;
        if (std::isinf(expected)) {
          CHECK(e.status == LpStatus::Unbounded);
          continue;
        }
        REQUIRE(e.status == LpStatus::Optimal);
        CHECK(e.value == Approx(expected).epsilon(1e-9).margin(1e-9));
        requireInBoxAndBalanced(net, e.point, 1e-9);
        // On a tree the injections determine the flows: the LP point really carries the bound.
        const std::vector<double> exact = cedplan::testing::treeFlows(net, netInjections(e.point));
        CHECK(exact[l] == Approx(e.value).epsilon(1e-9).margin(1e-9));
        ++compared;
      }
    }
  }
  CHECK(compared > 300);
}

TEST_CASE("capacity rows cap every relaxed flow at B*V*V", "[lp]") {
  const Network net = cedplan::testing::sixBusMeshed();  // key-free cycle: unbounded without rows
  FlowRelaxation with_rows(net, KeyLineSet(net.numLines()), FlowRelaxationOptions{});
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const FlowExtreme hi = with_rows.extremeFlow(LineIndex{l}, +1);
    REQUIRE(hi.status == LpStatus::Optimal);
    CHECK(hi.value <= net.capacity(LineIndex{l}) + 1e-9);
  }
}

TEST_CASE("stress points hit each line's extreme; random points are balanced, in the box, seeded", "[lp]") {
  const Network net = cedplan::testing::sixBusRadial();
  const StressPoints stress = lineStressPoints(net);
  CHECK(stress.problems.empty());
  REQUIRE(stress.points.size() == 2 * net.numLines());
  CHECK(stress.points[4].name == "max-flow 3-4");
  const std::vector<double> flows = cedplan::testing::treeFlows(net, netInjections(stress.points[4].inputs));
  CHECK(flows[lineId(net, "3-4").value()] == Approx(3.0).epsilon(1e-9));  // Table 5.2's ub = 3 < 2C = 3
  for (const RangePoint& p : stress.points) requireInBoxAndBalanced(net, p.inputs, 1e-9);

  const auto a = randomRangePoints(net, 50, 7);
  const auto b = randomRangePoints(net, 50, 7);
  REQUIRE(a.size() == 50);
  for (std::size_t i = 0; i < a.size(); ++i) {
    requireInBoxAndBalanced(net, a[i].inputs, 1e-9);
    CHECK(a[i].inputs.pref == b[i].inputs.pref);
  }
  CHECK(a[0].inputs.pref != randomRangePoints(net, 1, 8)[0].inputs.pref);
  requireInBoxAndBalanced(net, midRangePoint(net), 1e-12);
}
