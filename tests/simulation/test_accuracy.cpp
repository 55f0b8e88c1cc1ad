#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

// |a - b| < 1e-5 relative; quantities that settle to 0 (frequency offsets with an infinite bus)
// are compared against a floor of 1e-8 in their unit.
bool close(double a, double b) { return std::abs(a - b) <= 1e-5 * std::max({std::abs(a), std::abs(b), 1e-3}); }

void checkTolerancesConverged(const Network& net, const ControlConfiguration& control, const Scenario& scenario) {
  SimulationOptions coarse;  // defaults: rtol 1e-8, atol 1e-10
  SimulationOptions fine = coarse;
  fine.rtol /= 2.0;
  fine.atol /= 2.0;
  const SimulationResult a = simulate(net, control, scenario, coarse);
  const SimulationResult b = simulate(net, control, scenario, fine);
  REQUIRE(a.status == SimulationStatus::Ok);
  REQUIRE(b.status == SimulationStatus::Ok);
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    INFO("line " << net.line(LineIndex{l}).id << ": " << a.lines[l].max_abs_flow << " vs " << b.lines[l].max_abs_flow);
    CHECK(close(a.lines[l].max_abs_flow, b.lines[l].max_abs_flow));
  }
  for (std::size_t k = 0; k < net.numBuses(); ++k) {
    INFO("bus " << net.bus(BusIndex{k}).id);
    CHECK(std::abs(a.buses[k].final_delta_omega - b.buses[k].final_delta_omega) <=
          std::max(1e-5 * std::abs(b.buses[k].final_delta_omega), 1e-8));
    CHECK(close(a.buses[k].final_pg, b.buses[k].final_pg));
  }
}

}  // namespace

TEST_CASE("Halving rtol and atol changes the reported figures by < 1e-5 relative", "[accuracy]") {
  const Network six = sixBusRadial();
  checkTolerancesConverged(six, {{cedAt(six, "3", "3-4", 9.9, 0.2)}}, six.scenarios()[0]);
  const Network grid = gridTied3();
  checkTolerancesConverged(grid, {{cedAt(grid, "2", "2-4", 1.1 * 19.0 / 3.5, 0.2)}}, grid.scenarios()[0]);
}

TEST_CASE("Flow maxima are found between samples and internal steps", "[accuracy]") {
  // The reported maximum (internal steps + peak location on the interpolant) is never below the
  // maximum over 20001 uniform samples, and exceeds it by at most the sampling error.
  const Network grid = gridTied3();
  const SimulationResult r = simulate(grid, {{cedAt(grid, "2", "2-4", 1.1 * 19.0 / 3.5, 0.2)}},
                                      grid.scenarios()[0], accurateOptions(20001));
  REQUIRE(r.status == SimulationStatus::Ok);
  for (std::size_t l = 0; l < grid.numLines(); ++l) {
    double sampled = 0.0;
    for (std::size_t i = 0; i < r.series.time.size(); ++i)
      sampled = std::max(sampled, std::abs(r.series.flow[i * grid.numLines() + l]));
    INFO("line " << grid.line(LineIndex{l}).id);
    CHECK(r.lines[l].max_abs_flow >= sampled - 1e-9);
    CHECK(r.lines[l].max_abs_flow <= sampled + 1e-4);
  }
}

TEST_CASE("Time series keeps at most series_samples uniform samples", "[accuracy]") {
  const Network six = sixBusRadial();
  SimulationOptions options;
  options.series = true;
  options.series_samples = 50;
  const SimulationResult r = simulate(six, {{cedAt(six, "3", "3-4", 9.9, 0.2)}}, six.scenarios()[0], options);
  REQUIRE(r.status == SimulationStatus::Ok);
  REQUIRE(r.series.time.size() == 50);
  CHECK(r.series.time.front() == 0.0);
  CHECK(r.series.time.back() == Approx(40.0).margin(1e-12));
  CHECK(r.series.delta_omega.size() == 50 * six.numBuses());
  CHECK(r.series.flow.size() == 50 * six.numLines());
  CHECK(r.series.pg.size() == 50 * r.series.inverters.size());
  CHECK(r.series.gamma.size() == 50);
  // Bus 3's P_G sample equals the power balance: before the step it supplies its 1.25 load minus
  // what lines 1-3, 2-3 bring and 3-4 takes (1 + 1 - 0.75), i.e. 0.
  CHECK(r.series.pg[2] == Approx(0.0).margin(1e-9));
  SimulationOptions none;
  CHECK(simulate(six, {}, six.scenarios()[0], none).series.time.empty());
}
