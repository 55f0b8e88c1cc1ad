// Lemma 6.1 / Definition 6.7 against values derived by hand from eqs. (144)-(145), (157).
#include <catch2/catch.hpp>
#include <numbers>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/tension.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using cedplan::testing::busId;
using cedplan::testing::lineId;

namespace {
// D_k = 1/R + D' with R = pi/10, D' = 0.001 (SPEC §8).
const double kD = 10.0 / std::numbers::pi + 0.001;

KeyLineSet keyOf(const Network& net, std::initializer_list<const char*> ids) {
  KeyLineSet key(net.numLines());
  for (const char* id : ids) key.insert(lineId(net, id));
  return key;
}
}  // namespace

TEST_CASE("six-bus radial, key 3-4: tau = +-3.140606, gamma_max 9 (asymmetric) / 5 (symmetric)", "[tension]") {
  const Network net = cedplan::testing::sixBusRadial();
  const KeyLineSet key = keyOf(net, {"3-4"});
  const FlowBounds bounds = boundLineFlows(net, key, BoundMethod::Faithful);
  const LineIndex l34 = lineId(net, "3-4");
  // eq. (144) at CED end 3: (pg_max3 - pg_min4 + pl_max4 - LB(3->1) - LB(3->2) + UB(4->5) + UB(4->6)) / D
  //                       = (1 + 1 + 4 + 1 + 1 + 1 + 1) / D = 10 / D
  const TensionBounds t = tensionBounds(net, bounds, l34, busId(net, "3"));
  CHECK(t.tau_max == Approx(10.0 / kD).epsilon(1e-12));
  CHECK(t.tau_max == Approx(3.140606).epsilon(1e-6));
  CHECK(t.tau_min == Approx(-10.0 / kD).epsilon(1e-12));
  // eq. (157): asymmetric D_3 (10/D - 1/D) = 9; symmetric (10/D)/(2/D) = 5, both exact.
  CHECK(requiredGammaMax(net, l34, busId(net, "3"), Placement::Asymmetric, t) == Approx(9.0).epsilon(1e-12));
  CHECK(requiredGammaMax(net, l34, busId(net, "3"), Placement::Symmetric, t) == Approx(5.0).epsilon(1e-12));
  // Seen from the other end the tension changes sign; the bound is the same.
  const TensionBounds t4 = tensionBounds(net, bounds, l34, busId(net, "4"));
  CHECK(t4.tau_max == Approx(-t.tau_min).epsilon(1e-12));
  CHECK(requiredGammaMax(net, l34, busId(net, "4"), Placement::Asymmetric, t4) == Approx(9.0).epsilon(1e-12));
}

TEST_CASE("grid-tied, key 2-4 to the infinite bus: every x/D_4 term vanishes", "[tension]") {
  const Network net = cedplan::testing::gridTied3();
  const KeyLineSet key = keyOf(net, {"2-4"});
  const FlowBounds bounds = boundLineFlows(net, key, BoundMethod::Faithful);
  REQUIRE(bounds.status == BoundsStatus::Ok);
  // By hand with E_Key = {2-4}: ub(1-2) = 1, lb(1-2) = -5, ub(2-3) = 6, lb(2-3) = 0.
  // tau_max = (pg_max2 - LB(2->1) - LB(2->3)) / D_2 = (2 + 1 - 0) / D = 3 / D
  // tau_min = (pg_min2 - pl_max2 - UB(2->1) - UB(2->3)) / D_2 = (-2 - 6 - 5 - 6) / D = -19 / D
  const LineIndex l24 = lineId(net, "2-4");
  const TensionBounds t = tensionBounds(net, bounds, l24, busId(net, "2"));
  CHECK(t.tau_max == Approx(3.0 / kD).epsilon(1e-12));
  CHECK(t.tau_min == Approx(-19.0 / kD).epsilon(1e-12));
  // eq. (157) asymmetric with 1/D_4 = 0: D_2 * 19/D / 3.5 = 19/3.5
  CHECK(requiredGammaMax(net, l24, busId(net, "2"), Placement::Asymmetric, t) == Approx(19.0 / 3.5).epsilon(1e-12));
}

TEST_CASE("required gamma_max is never below 1", "[tension]") {
  const Network net = cedplan::testing::sixBusRadial();
  const TensionBounds weak{0.1, -0.1};
  CHECK(requiredGammaMax(net, lineId(net, "3-4"), busId(net, "3"), Placement::Asymmetric, weak) == 1.0);
  CHECK(requiredGammaMax(net, lineId(net, "3-4"), busId(net, "3"), Placement::Symmetric, weak) == 1.0);
}
