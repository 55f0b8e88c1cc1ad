// designConfiguration end to end on the SPEC's networks; expected values derived by hand
// (see test_tension.cpp for the tau/gamma derivations).
#include <catch2/catch.hpp>
#include <numbers>

#include "cedplan/analysis/design.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using cedplan::testing::busId;
using cedplan::testing::lineId;

namespace {
const double kD = 10.0 / std::numbers::pi + 0.001;

const DesignCheck& check(const Design& d, const std::string& name) {
  for (const DesignCheck& c : d.checks)
    if (c.name == name) return c;
  FAIL("no check named " << name);
  return d.checks.front();
}

void requireAllChecksPass(const Design& d) {
  REQUIRE(d.checks.size() == 5);
  for (const DesignCheck& c : d.checks) {
    INFO(c.name << ": " << c.detail);
    CHECK(c.pass);
  }
}
}  // namespace

TEST_CASE("six-bus radial, asymmetric: the search picks {3-4}, CED at bus 3, gamma_max 9 x 1.1", "[design]") {
  const Network net = cedplan::testing::sixBusRadial();
  DesignOptions options;
  options.placement = PlacementPolicy::Asymmetric;
  const Design d = designConfiguration(net, options);
  REQUIRE(d.valid);
  requireAllChecksPass(d);
  CHECK(d.key_source == "search");
  CHECK(d.key.lines() == std::vector<LineIndex>{lineId(net, "3-4")});
  REQUIRE(d.ced.size() == 1);
  CHECK(d.ced[0].assignment.bus == busId(net, "3"));  // both ends need 9: the from end is kept
  CHECK(d.ced[0].assignment.partner == busId(net, "4"));
  CHECK(d.ced[0].assignment.placement == Placement::Asymmetric);
  CHECK(d.ced[0].tension.tau_max == Approx(3.140606).epsilon(1e-6));
  CHECK(d.ced[0].gamma_max_required == Approx(9.0).epsilon(1e-12));
  CHECK(d.ced[0].gamma_max == Approx(9.9).epsilon(1e-12));
  CHECK(d.ced[0].epsilon == 0.2);
  CHECK(d.droop_buses.size() == 5);
  REQUIRE(d.search.has_value());
  CHECK(d.search->proven);  // the deployable minimal search proves {3-4} smallest
  CHECK(d.search->minimum_size == 1u);
}

TEST_CASE("design with the dissertation's Procedure 5.2 (mode all) picks the same set", "[design]") {
  const Network net = cedplan::testing::sixBusRadial();
  DesignOptions options;
  options.search.mode = SearchMode::All;
  const Design d = designConfiguration(net, options);
  REQUIRE(d.valid);
  REQUIRE(d.search.has_value());
  CHECK(d.search->satisficing.size() == 16);
  CHECK(d.key.lines() == std::vector<LineIndex>{lineId(net, "3-4")});
}

TEST_CASE("auto placement is symmetric without an infinite bus (Lemma 6.4 keeps the droop powers)", "[design]") {
  const Network net = cedplan::testing::sixBusRadial();
  const Design d = designConfiguration(net, DesignOptions{});
  REQUIRE(d.valid);
  requireAllChecksPass(d);
  REQUIRE(d.ced.size() == 2);
  for (const CedDesign& c : d.ced) {
    CHECK(c.assignment.placement == Placement::Symmetric);
    CHECK(c.gamma_max_required == Approx(5.0).epsilon(1e-12));
    CHECK(c.gamma_max == Approx(5.5).epsilon(1e-12));
  }
}

TEST_CASE("six-bus radial, symmetric placement: CED at both ends, gamma_max 5", "[design]") {
  const Network net = cedplan::testing::sixBusRadial();
  DesignOptions options;
  options.placement = PlacementPolicy::Symmetric;
  options.gamma_margin = 1.0;
  const Design d = designConfiguration(net, options);
  REQUIRE(d.valid);
  REQUIRE(d.ced.size() == 2);
  CHECK(d.ced[0].assignment.bus == busId(net, "3"));
  CHECK(d.ced[1].assignment.bus == busId(net, "4"));
  CHECK(d.ced[1].assignment.partner == busId(net, "3"));
  for (const CedDesign& c : d.ced) {
    CHECK(c.assignment.placement == Placement::Symmetric);
    CHECK(c.gamma_max_required == Approx(5.0).epsilon(1e-12));
    CHECK(c.gamma_max == Approx(5.0).epsilon(1e-12));
  }
  CHECK(d.droop_buses.size() == 4);
}

TEST_CASE("grid-tied, faithful: key 2-4 enforced at bus 2 against the infinite bus", "[design]") {
  const Network net = cedplan::testing::gridTied3();
  DesignOptions options;
  options.method = BoundMethod::Faithful;
  const Design d = designConfiguration(net, options);
  REQUIRE(d.valid);
  requireAllChecksPass(d);
  CHECK(d.key.lines() == std::vector<LineIndex>{lineId(net, "2-4")});
  REQUIRE(d.ced.size() == 1);
  CHECK(d.ced[0].assignment.bus == busId(net, "2"));
  CHECK(d.ced[0].assignment.partner == busId(net, "4"));
  CHECK(d.ced[0].tension.tau_max == Approx(3.0 / kD).epsilon(1e-12));
  CHECK(d.ced[0].tension.tau_min == Approx(-19.0 / kD).epsilon(1e-12));
  CHECK(d.ced[0].gamma_max_required == Approx(19.0 / 3.5).epsilon(1e-12));
  CHECK_FALSE(d.ced[0].tension_exact.has_value());
  CHECK(d.droop_buses == std::vector<BusIndex>{busId(net, "1")});
}

TEST_CASE("grid-tied, lp (default): the exact tension LP lowers gamma_max to 13.5/3.5", "[design][lp]") {
  // By hand: eq. (145) sums UB(2->1) = 5 and UB(2->3) = 6 separately; jointly, bus 2 can send at
  // most its own 2 plus 3.5 over the enforced tie line, so UB(2->1) + UB(2->3) <= 5.5 and
  // tau_min = (pg_min2 - pl_max2 - 5.5) / D = -13.5 / D (docs/lp-method.md).
  const Network net = cedplan::testing::gridTied3();
  const Design d = designConfiguration(net, DesignOptions{});
  REQUIRE(d.valid);
  requireAllChecksPass(d);
  REQUIRE(d.ced.size() == 1);
  REQUIRE(d.ced[0].tension_exact.has_value());
  CHECK(d.ced[0].tension_sum.tau_min == Approx(-19.0 / kD).epsilon(1e-12));
  CHECK(d.ced[0].tension_exact->tau_min == Approx(-13.5 / kD).epsilon(1e-9));
  CHECK(d.ced[0].tension.tau_min == Approx(-13.5 / kD).epsilon(1e-9));
  CHECK(d.ced[0].tension.tau_max == Approx(3.0 / kD).epsilon(1e-9));
  CHECK(d.ced[0].gamma_max_required == Approx(13.5 / 3.5).epsilon(1e-9));
}

TEST_CASE("star: plain droop is already safe, so the configuration has no CED inverter", "[design]") {
  // E_Key = {} by hand: ub(1-k) = min(0 + 4*1, 1 + 1) = 2 = pmax, lb(1-k) = max(-1, -13) = -1.
  const Network net = cedplan::testing::star6();
  const Design d = designConfiguration(net, DesignOptions{});
  REQUIRE(d.valid);
  requireAllChecksPass(d);
  CHECK(d.key.empty());
  CHECK(d.ced.empty());
  CHECK(d.droop_buses.size() == 5);
}

TEST_CASE("meshed: the only cycle runs through network buses, so no configuration exists", "[design]") {
  const Network net = cedplan::testing::sixBusMeshed();
  const Design d = designConfiguration(net, DesignOptions{});
  CHECK_FALSE(d.valid);
  CHECK_THAT(d.reason, Catch::Contains("admits a Definition 6.6 placement"));
  REQUIRE(d.search.has_value());
  CHECK(d.search->proven);  // proven: no deployable satisficing set exists
  // The smallest satisficing set is reported: it passes Theorem 5.1 but has a line between two
  // network buses (every satisficing set must break the cycle 4-5-6 of network buses).
  CHECK(check(d, "theorem_5_1").pass);
  CHECK_FALSE(check(d, "key_lines_deployable").pass);
  CHECK_THAT(check(d, "key_lines_deployable").detail, Catch::Contains("is a network bus"));
}

TEST_CASE("a given key line at a network bus is reported undeployable", "[design]") {
  const Network net = cedplan::testing::star6();
  DesignOptions options;
  KeyLineSet key(net.numLines());
  key.insert(lineId(net, "1-2"));
  options.key = key;
  const Design d = designConfiguration(net, options);
  CHECK_FALSE(d.valid);
  CHECK(d.key_source == "given");
  CHECK(check(d, "theorem_5_1").pass);
  CHECK_FALSE(check(d, "key_lines_deployable").pass);
  CHECK_FALSE(check(d, "definition_6_6").pass);
  CHECK_THAT(d.reason, Catch::Contains("bus 1 is a network bus"));
}

TEST_CASE("a given key set that is not satisficing fails Theorem 5.1", "[design]") {
  const Network net = cedplan::testing::sixBusRadial();
  DesignOptions options;
  KeyLineSet key(net.numLines());
  key.insert(lineId(net, "1-3"));
  options.key = key;
  const Design d = designConfiguration(net, options);
  CHECK_FALSE(d.valid);
  CHECK_FALSE(check(d, "theorem_5_1").pass);
  CHECK_THAT(check(d, "theorem_5_1").detail, Catch::Contains("3-4"));
}

TEST_CASE("design options are validated", "[design]") {
  DesignOptions options;
  CHECK(designOptionProblems(options).empty());
  options.gamma_margin = 0.9;
  options.epsilon = 1.0;
  CHECK(designOptionProblems(options).size() == 2);
}
