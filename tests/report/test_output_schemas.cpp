// Real outputs of every command on every SPEC network validate against schemas/*.schema.json.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/analysis/design.hpp"
#include "cedplan/report/json_report.hpp"
#include "support/example_networks.hpp"
#include "support/json_schema.hpp"

using namespace cedplan;
using cedplan::testing::schemaViolations;

namespace {

std::vector<Network> exampleNetworks() {
  return {cedplan::testing::sixBusRadial(), cedplan::testing::gridTied3(), cedplan::testing::star6(),
          cedplan::testing::sixBusMeshed()};
}

void requireValid(const nlohmann::json& doc, const std::string& schema) {
  const auto violations = schemaViolations(doc, schema);
  INFO(doc.dump(2));
  for (const std::string& v : violations) INFO(v);
  CHECK(violations.empty());
}

}  // namespace

TEST_CASE("bounds, search, cuts and design outputs follow their schemas", "[report][schema]") {
  for (const Network& net : exampleNetworks()) {
    SECTION(net.name()) {
      for (const BoundMethod method : {BoundMethod::Faithful, BoundMethod::Tightened}) {
        const KeyLineSet none(net.numLines());
        requireValid(boundsReport(net, none, method, boundLineFlows(net, none, method)), "bounds.schema.json");
        const KeyLineSet all = KeyLineSet::all(net.numLines());
        requireValid(boundsReport(net, all, method, boundLineFlows(net, all, method)), "bounds.schema.json");
        SearchOptions search;
        search.bounds.method = method;
        requireValid(searchReport(net, search, searchKeyLineSets(net, search)), "search.schema.json");
        DesignOptions design;
        design.search.bounds.method = method;
        requireValid(designReport(net, design, designConfiguration(net, design)), "design.schema.json");
      }
      Injections zero{std::vector<double>(net.numBuses(), 0.0), std::vector<double>(net.numBuses(), 0.0)};
      requireValid(cutsReport(net, checkCuts(net, zero)), "cuts.schema.json");
      for (const Scenario& s : net.scenarios())
        requireValid(cutsReport(net, checkCuts(net, inputsAt(s, net.numBuses(), s.duration))), "cuts.schema.json");
    }
  }
}

TEST_CASE("the schemas reject what they must", "[report][schema]") {
  const Network net = cedplan::testing::sixBusRadial();
  const Design d = designConfiguration(net, DesignOptions{});
  nlohmann::json doc = designReport(net, DesignOptions{}, d);
  REQUIRE(schemaViolations(doc, "design.schema.json").empty());
  doc["checks"][0]["pass"] = false;  // valid: true with a failing check
  CHECK_FALSE(schemaViolations(doc, "design.schema.json").empty());
  nlohmann::json bounds = boundsReport(net, d.key, BoundMethod::Faithful, d.bounds);
  bounds["lines"][0]["ub"] = nullptr;  // NaN written as null must never pass
  CHECK_FALSE(schemaViolations(bounds, "bounds.schema.json").empty());
}

TEST_CASE("numbers: infinities become strings, NaN is an error, output is deterministic", "[report]") {
  CHECK(jsonNumber(std::numeric_limits<double>::infinity(), "x") == "inf");
  CHECK(jsonNumber(-std::numeric_limits<double>::infinity(), "x") == "-inf");
  CHECK(jsonNumber(0.1, "x").get<double>() == 0.1);
  CHECK_THROWS_AS(jsonNumber(std::nan(""), "x"), NumericalError);
  const Network net = cedplan::testing::gridTied3();
  const Design d = designConfiguration(net, DesignOptions{});
  const std::string a = toJsonText(designReport(net, DesignOptions{}, d));
  const std::string b = toJsonText(designReport(net, DesignOptions{}, designConfiguration(net, DesignOptions{})));
  CHECK(a == b);
  // Shortest round-trip formatting: the printed gamma parses back to the same double.
  const double gamma = nlohmann::json::parse(a)["ced"][0]["gamma_max_required"].get<double>();
  CHECK(gamma == d.ced[0].gamma_max_required);
}
