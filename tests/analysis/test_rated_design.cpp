// The design chosen by its worst case (issue 11 item 6): `auto` is never worse than `symmetric`
// or `asymmetric`, the chosen alternative is the best of those bounded, and its duty bound is the
// one boundInverterDuties gives for its configuration (a second, independent call).
#include <catch2/catch.hpp>

#include "../support/example_networks.hpp"
#include "../support/generators.hpp"
#include "cedplan/analysis/rated_design.hpp"

using namespace cedplan;

namespace {

// The rank of rated_design.hpp: within rating first, a CED rating before a droop inverter out of
// range, then the least excess; larger is worse.
int statusRank(RatingStatus s) {
  switch (s) {
    case RatingStatus::WithinRating: return 0;
    case RatingStatus::NeedsLargerCedRating: return 1;
    case RatingStatus::DroopOutOfRange: return 2;
    case RatingStatus::NotBounded: break;
  }
  return 3;
}

// a is no worse than b (up to the bound's tolerance).
bool noWorse(const RatingAssessment& a, const RatingAssessment& b) {
  if (statusRank(a.status) != statusRank(b.status)) return statusRank(a.status) < statusRank(b.status);
  if (a.status == RatingStatus::WithinRating) return a.ced_duty <= b.ced_duty + 1e-9;
  return a.rating_excess <= b.rating_excess + 1e-9;
}

RatedDesign rated(const Network& net, PlacementPolicy policy) {
  DesignOptions options;
  options.placement = policy;
  return designByWorstCase(net, options);
}

void checkAutoNeverWorse(const Network& net) {
  const RatedDesign a = rated(net, PlacementPolicy::Auto);
  const RatedDesign s = rated(net, PlacementPolicy::Symmetric);
  const RatedDesign y = rated(net, PlacementPolicy::Asymmetric);
  if (s.design.valid) {
    REQUIRE(a.design.valid);
    CHECK(noWorse(a.rating, s.rating));
  }
  if (y.design.valid) {
    REQUIRE(a.design.valid);
    CHECK(noWorse(a.rating, y.rating));
  }
  if (!a.design.valid) return;
  // The chosen one is no worse than any alternative bounded (the comparison's capped bounds may
  // only be looser than the final full bound).
  REQUIRE(a.chosen.has_value());
  for (const DesignAlternative& alt : a.alternatives) CHECK(noWorse(a.rating, alt.rating));
  // Its duties are those of its configuration, bounded again independently.
  const DutyBounds again = boundInverterDuties(net, a.control);
  REQUIRE(again.status == DutyBoundsStatus::Ok);
  REQUIRE(again.inverters.size() == a.duties.inverters.size());
  for (std::size_t i = 0; i < again.inverters.size(); ++i) {
    CHECK(again.inverters[i].supply.bound == Approx(a.duties.inverters[i].supply.bound).margin(1e-9));
    CHECK(again.inverters[i].sink.bound == Approx(a.duties.inverters[i].sink.bound).margin(1e-9));
  }
  CHECK(assessRating(net, again).rating_excess == Approx(a.rating.rating_excess).margin(1e-9));
}

}  // namespace

TEST_CASE("rated design: six-bus radial keeps the symmetric pair at epsilon 0.01, duty [-1.0100, 3.0055]",
          "[analysis][rated-design]") {
  const Network net = cedplan::testing::sixBusRadial();
  const RatedDesign r = rated(net, PlacementPolicy::Auto);
  REQUIRE(r.design.valid);
  REQUIRE(r.control.ced.size() == 2);
  for (const CedControl& c : r.control.ced) CHECK(c.epsilon == 0.01);  // the least excess: no candidate is within
  CHECK(r.rating.status == RatingStatus::NeedsLargerCedRating);
  // The figure: both CED inverters need an upper duty of about 3.0 (3.0055 at epsilon 0.01;
  // by hand: load 4 at bus 3 less the (1 - epsilon) pmax line share ... see test_duty_bounds).
  for (const CedControl& c : r.control.ced) {
    const InverterDuty* d = r.duties.find(c.bus);
    REQUIRE(d != nullptr);
    CHECK(d->supply.bound == Approx(3.0055).margin(1e-4));
    CHECK(d->sink.bound == Approx(-1.0100).margin(1e-4));
  }
  // The asymmetric alternatives drive the droop inverters out of range: ranked after the pair.
  bool saw_asymmetric = false;
  for (const DesignAlternative& a : r.alternatives)
    if (a.ced.size() == 1) {
      saw_asymmetric = true;
      CHECK(a.rating.status == RatingStatus::DroopOutOfRange);
    }
  CHECK(saw_asymmetric);
  checkAutoNeverWorse(net);
}

TEST_CASE("rated design: --epsilon fixed is kept", "[analysis][rated-design]") {
  const Network net = cedplan::testing::gridTied3();
  DesignOptions options;
  options.epsilon = 0.2;
  RatedDesignOptions fixed;
  fixed.fixed_epsilon = true;
  const RatedDesign r = designByWorstCase(net, options, fixed);
  REQUIRE(r.design.valid);
  for (const CedControl& c : r.control.ced) CHECK(c.epsilon == 0.2);
  for (const DesignAlternative& a : r.alternatives) CHECK(a.epsilon == 0.2);
  // grid_tied3 at epsilon 0.2: the CED inverter needs 2.6507 (docs/verification.md), at 0.01 2.0349.
  CHECK(r.duties.find(r.control.ced.front().bus)->supply.bound == Approx(2.6507).margin(1e-4));
  CHECK(designByWorstCase(net, DesignOptions{}).duties.find(r.control.ced.front().bus)->supply.bound ==
        Approx(2.0349).margin(1e-4));
}

TEST_CASE("rated design: auto is never worse than symmetric or asymmetric on random trees", "[analysis][rated-design]") {
  cedplan::testing::GeneratorOptions g;
  g.num_buses = 5;
  std::size_t designed = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    INFO("seed " << seed);
    const Network net = cedplan::testing::randomNetwork(g, seed);
    checkAutoNeverWorse(net);
    designed += rated(net, PlacementPolicy::Auto).design.valid ? 1 : 0;
  }
  CHECK(designed >= 4);  // the property is not vacuous
}
