// Definitions 6.2 / 6.6: allowed deployments and the independent violation check.
#include <catch2/catch.hpp>

#include "cedplan/analysis/placement.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using cedplan::testing::busId;
using cedplan::testing::lineId;

namespace {
KeyLineSet keyOf(const Network& net, std::initializer_list<const char*> ids) {
  KeyLineSet key(net.numLines());
  for (const char* id : ids) key.insert(lineId(net, id));
  return key;
}
}  // namespace

TEST_CASE("a key line between two inverters has both asymmetric ends and symmetric", "[placement]") {
  const Network net = cedplan::testing::sixBusRadial();
  const KeyLineSet key = keyOf(net, {"3-4"});
  const auto options = deployOptions(net, key, lineId(net, "3-4"), PlacementPolicy::Auto);
  REQUIRE(options.size() == 3);
  CHECK(options[0].ced_end == busId(net, "3"));
  CHECK(options[0].placement == Placement::Asymmetric);
  CHECK(options[1].ced_end == busId(net, "4"));
  CHECK(options[2].placement == Placement::Symmetric);
  CHECK(deployOptions(net, key, lineId(net, "3-4"), PlacementPolicy::Symmetric).size() == 1);
  CHECK(deployOptions(net, key, lineId(net, "3-4"), PlacementPolicy::Asymmetric).size() == 2);
}

TEST_CASE("a bus on two key lines can only be their droop end", "[placement]") {
  const Network net = cedplan::testing::sixBusRadial();
  const KeyLineSet key = keyOf(net, {"1-3", "2-3", "3-4"});
  // Bus 3 carries three key lines: only 1, 2 and 4 can host CED inverters.
  const auto options = deployOptions(net, key, lineId(net, "3-4"), PlacementPolicy::Auto);
  REQUIRE(options.size() == 1);
  CHECK(options[0].ced_end == busId(net, "4"));
  CHECK(deployOptions(net, key, lineId(net, "3-4"), PlacementPolicy::Symmetric).empty());
  const std::string why = whyNotDeployable(net, key, lineId(net, "3-4"), PlacementPolicy::Symmetric);
  CHECK_THAT(why, Catch::Contains("bus 3 is incident to 3 key lines"));
}

TEST_CASE("lines at a network bus cannot be deployed; the explanation says why", "[placement]") {
  const Network star = cedplan::testing::star6();
  const KeyLineSet key = keyOf(star, {"1-2"});
  CHECK(deployOptions(star, key, lineId(star, "1-2"), PlacementPolicy::Auto).empty());
  const std::string why = whyNotDeployable(star, key, lineId(star, "1-2"), PlacementPolicy::Auto);
  CHECK_THAT(why, Catch::Contains("bus 1 is a network bus"));
  CHECK_THAT(why, Catch::Contains("key line 1-2"));
  const Network meshed = cedplan::testing::sixBusMeshed();
  const KeyLineSet k2 = keyOf(meshed, {"6-5"});
  CHECK_THAT(whyNotDeployable(meshed, k2, lineId(meshed, "6-5"), PlacementPolicy::Auto),
             Catch::Contains("bus 6 is a network bus") && Catch::Contains("bus 5 is a network bus"));
}

TEST_CASE("an infinite bus may be the droop end of an asymmetric line, never CED", "[placement]") {
  const Network net = cedplan::testing::gridTied3();
  const KeyLineSet key = keyOf(net, {"2-4"});
  const auto options = deployOptions(net, key, lineId(net, "2-4"), PlacementPolicy::Auto);
  REQUIRE(options.size() == 1);
  CHECK(options[0].ced_end == busId(net, "2"));
  CHECK(options[0].placement == Placement::Asymmetric);
  CHECK(deployOptions(net, key, lineId(net, "2-4"), PlacementPolicy::Symmetric).empty());
}

TEST_CASE("placementViolations catches each case of Definition 6.6", "[placement]") {
  const Network net = cedplan::testing::sixBusRadial();
  const KeyLineSet key = keyOf(net, {"3-4", "4-5"});
  const LineIndex l34 = lineId(net, "3-4");
  const LineIndex l45 = lineId(net, "4-5");
  const BusIndex b3 = busId(net, "3"), b4 = busId(net, "4"), b5 = busId(net, "5");
  // Valid: CED at 3 for 3-4 and at 5 for 4-5, bus 4 plain droop for both.
  CHECK(placementViolations(net, key, {{b3, l34, Placement::Asymmetric, b4}, {b5, l45, Placement::Asymmetric, b4}})
            .empty());
  // Case 4: partner 4 is CED for another line.
  CHECK_FALSE(
      placementViolations(net, key, {{b3, l34, Placement::Asymmetric, b4}, {b4, l45, Placement::Asymmetric, b5}})
          .empty());
  // A key line without an enforcer.
  const auto missing = placementViolations(net, key, {{b3, l34, Placement::Asymmetric, b4}});
  REQUIRE(missing.size() == 1);
  CHECK_THAT(missing.front(), Catch::Contains("4-5 has no CED inverter"));
  // Symmetric needs both halves.
  CHECK(placementViolations(net, keyOf(net, {"3-4"}),
                            {{b3, l34, Placement::Symmetric, b4}, {b4, l34, Placement::Symmetric, b3}})
            .empty());
  CHECK_FALSE(placementViolations(net, keyOf(net, {"3-4"}), {{b3, l34, Placement::Symmetric, b4}}).empty());
  // Case 1: partner is a network bus.
  const Network star = cedplan::testing::star6();
  KeyLineSet sk(star.numLines());
  sk.insert(lineId(star, "1-2"));
  CHECK_FALSE(placementViolations(star, sk, {{busId(star, "2"), lineId(star, "1-2"), Placement::Asymmetric,
                                              busId(star, "1")}})
                  .empty());
}
