// designConfiguration end to end on the SPEC's networks; expected values derived by hand
// (see test_tension.cpp for the tau/gamma derivations).
#include <catch2/catch.hpp>
#include <numbers>

#include "cedplan/analysis/design.hpp"
#include "cedplan/report/outcome_text.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using cedplan::testing::busId;
using cedplan::testing::lineId;

namespace {
const double kD = 10.0 / std::numbers::pi + 0.001;

const DesignCheck& check(const Design& d, DesignCheckId id) {
  for (const DesignCheck& c : d.checks)
    if (c.id == id) return c;
  FAIL("no check " << toString(id));
  return d.checks.front();
}

void requireAllChecksPass(const Design& d) {
  REQUIRE(d.checks.size() == 5);
  for (const DesignCheck& c : d.checks) {
    INFO(toString(c.id));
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
  CHECK(d.key_source == KeySource::Search);
  CHECK(d.selection == KeySelectionOutcome::Chosen);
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
  CHECK(d.search->proven());  // the deployable minimal search proves {3-4} smallest
  CHECK(d.search->minimumSize() == 1u);
  CHECK(d.search->summary.stopped_by == SearchStop::None);
}

TEST_CASE("design with the dissertation's Procedure 5.2 (mode all) picks the same set", "[design]") {
  const Network net = cedplan::testing::sixBusRadial();
  DesignOptions options;
  options.search.mode = SearchMode::All;
  const Design d = designConfiguration(net, options);
  REQUIRE(d.valid);
  REQUIRE(d.search.has_value());
  CHECK(d.search->satisficing().size() == 16);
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
  options.search.bounds.method = BoundMethod::Faithful;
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
  CHECK(d.selection == KeySelectionOutcome::NoneDeployable);
  CHECK_THAT(designReason(net, d), Catch::Contains("admits a Definition 6.6 placement"));
  REQUIRE(d.search.has_value());
  CHECK(d.search->proven());  // proven: no deployable satisficing set exists
  // The smallest satisficing set is reported: it passes Theorem 5.1 but has a line between two
  // network buses (every satisficing set must break the cycle 4-5-6 of network buses).
  CHECK(check(d, DesignCheckId::Theorem51).pass);
  CHECK_FALSE(check(d, DesignCheckId::KeyLinesDeployable).pass);
  CHECK_THAT(checkDetail(net, d, check(d, DesignCheckId::KeyLinesDeployable)), Catch::Contains("is a network bus"));
}

TEST_CASE("a given key line at a network bus is reported undeployable", "[design]") {
  const Network net = cedplan::testing::star6();
  DesignOptions options;
  KeyLineSet key(net.numLines());
  key.insert(lineId(net, "1-2"));
  options.key = key;
  const Design d = designConfiguration(net, options);
  CHECK_FALSE(d.valid);
  CHECK(d.key_source == KeySource::Given);
  CHECK(check(d, DesignCheckId::Theorem51).pass);
  CHECK_FALSE(check(d, DesignCheckId::KeyLinesDeployable).pass);
  CHECK(check(d, DesignCheckId::KeyLinesDeployable).lines == std::vector<LineIndex>{lineId(net, "1-2")});
  CHECK_FALSE(check(d, DesignCheckId::Definition66).pass);
  CHECK_THAT(designReason(net, d), Catch::Contains("bus 1 is a network bus"));
}

TEST_CASE("a given key set that is not satisficing fails Theorem 5.1", "[design]") {
  const Network net = cedplan::testing::sixBusRadial();
  DesignOptions options;
  KeyLineSet key(net.numLines());
  key.insert(lineId(net, "1-3"));
  options.key = key;
  const Design d = designConfiguration(net, options);
  CHECK_FALSE(d.valid);
  CHECK_FALSE(check(d, DesignCheckId::Theorem51).pass);
  CHECK(check(d, DesignCheckId::Theorem51).lines == std::vector<LineIndex>{lineId(net, "3-4")});
  CHECK(checkDetail(net, d, check(d, DesignCheckId::Theorem51)) == "bounds exceed pmax on 3-4");
  CHECK(designReason(net, d) == "theorem_5_1: bounds exceed pmax on 3-4");
}

TEST_CASE("design options are validated", "[design]") {
  DesignOptions options;
  CHECK(optionProblems(options).empty());
  options.gamma_margin = 0.9;
  options.epsilon = 1.0;
  const std::vector<OptionProblem> problems = optionProblems(options);
  REQUIRE(problems.size() == 2);
  CHECK(problems[0].message() == "gamma_margin = 0.9: must satisfy 1 <= gamma_margin < inf");
  CHECK(problems[1].message() == "epsilon = 1: must satisfy 0 < epsilon < 1");
  options = DesignOptions{};
  options.search.threads = 0;
  options.search.time_limit = -1.0;
  REQUIRE(optionProblems(options).size() == 2);
  CHECK(optionProblems(options)[0].option == "threads");
  CHECK(optionProblems(options)[1].option == "time_limit");
}

TEST_CASE("the design's steps: the chosen key set's deployment is the one checked and reported", "[design]") {
  // Six-bus radial, symmetric (no infinite bus): {3-4} with CED at 3 and at 4, gamma 5.5 (README).
  const Network net = cedplan::testing::sixBusRadial();
  DesignOptions options;
  const KeySelection selection = selectKeySet(net, options);
  REQUIRE(selection.outcome == KeySelectionOutcome::Chosen);
  REQUIRE(selection.deployment.key.lines() == std::vector<LineIndex>{lineId(net, "3-4")});
  REQUIRE(selection.deployment.placements.size() == 1);
  CHECK(selection.deployment.placements[0].options.size() == 1);  // auto: the symmetric option only
  REQUIRE(selection.deployment.ced.size() == 2);
  CHECK(selection.deployment.worstRequiredGamma() == Approx(5.0).epsilon(1e-9));
  // The same as the steps run one by one on the chosen set.
  FlowBoundEvaluator evaluator(net, options.bounds());
  const KeySetDeployment again = deployKeySet(evaluator, selection.deployment.key, options);
  CHECK(again.ced.size() == 2);
  CHECK(again.ced[0].gamma_max_required == selection.deployment.ced[0].gamma_max_required);
  const Design d = designConfiguration(net, options);
  REQUIRE(d.valid);
  CHECK(d.ced[0].gamma_max == Approx(5.5).epsilon(1e-9));
  CHECK(d.gamma_margin == 1.1);
  const ControlConfiguration control = controlFromDesign(d);
  REQUIRE(control.ced.size() == 2);
  CHECK(control.ced[0].gamma_max == d.ced[0].gamma_max);
  CHECK(control.ced[1].bus == busId(net, "4"));
  CHECK(checkDetail(net, d, check(d, DesignCheckId::Definition67)) ==
        "every gamma_max >= its eq. (157) bound (margin 1.1)");
}
