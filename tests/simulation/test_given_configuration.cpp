// `run --config`: the main job verifying a given configuration instead of designing one.
#include <catch2/catch.hpp>

#include "cedplan/simulation/main_job.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using cedplan::testing::lineId;

TEST_CASE("Main job with a given all-incident configuration: verified by simulation, nothing designed", "[main-job][given]") {
  const Network net = cedplan::testing::sixBusRadial();
  ControlConfiguration control;
  for (const char* id : {"3", "4"}) {
    const BusIndex b = *net.findBus(id);
    control.ced.push_back({b, net.incident(b).front().line, 1.0, 0.1, CedLaw::AllIncident, 0.1});
  }
  MainJobOptions options;
  options.verification.samples = 6;
  options.configuration = control;
  const MainJob job = runMainJob(net, options);
  CHECK(job.configuration_given);
  CHECK_FALSE(job.design.search.has_value());        // no key line search
  CHECK(job.design.ced.empty());                      // no gains sized
  CHECK(job.design.key.size() == net.numLines());     // every line incident to 3 or 4 is enforced
  CHECK(job.duties.inverters.empty());                // eq. (51) is not bounded: simulation only
  REQUIRE(job.rating.control.ced.size() == 2);
  CHECK(job.rating.control.ced[0].law == CedLaw::AllIncident);
  // The file's scenario, 2 stress points per line and the samples, each under CED and droop.
  REQUIRE(job.verification.scenarios.size() == 1 + 2 * net.numLines() + 6);
  for (const ScenarioVerification& sv : job.verification.scenarios) {
    INFO(sv.scenario.name);
    CHECK(sv.ced_ran);
    CHECK(sv.ced.status == SimulationStatus::Ok);
    CHECK(sv.ced_violations.empty());  // the barrier holds every line below its pmax
  }
  // load-shift-to-bus-4: plain droop slips, the given CED synchronizes.
  const ScenarioVerification& file = job.verification.scenarios.front();
  CHECK_FALSE(file.droop.synchronized);
  CHECK(file.ced.synchronized);
  CHECK(job.verdict != Verdict::Interrupted);
  // Rated from the simulations: bus 3 absorbs at least what it does in load-shift-to-bus-4,
  // 0.25 + x - 2 = -0.7615 with gamma(x) x = 1.75 (x = 0.98851, test_chapter4_all_incident.cpp).
  CHECK(job.rating.choices[0].rating_min <= -0.7614);
  CHECK(job.rating.choices[1].rating_max >= 0.7614);
}

TEST_CASE("Main job with a given single-line configuration: its inverters rated by the duty bound", "[main-job][given]") {
  const Network net = cedplan::testing::gridTied3();
  ControlConfiguration control;
  control.ced.push_back({*net.findBus("2"), lineId(net, "2-4"), 1.1 * 19.0 / 3.5, 0.2});
  MainJobOptions options;
  options.verification.samples = 4;
  options.configuration = control;
  const MainJob job = runMainJob(net, options);
  CHECK(job.configuration_given);
  REQUIRE(job.duties.status == DutyBoundsStatus::Ok);
  REQUIRE(job.rating.choices.size() == 1);
  // The tie must bring up to 5 p.u. from the grid and may carry 3.5: bus 2 supplies more than its
  // pg_max = 2 at the worst corner, so the bound says it needs a larger rating.
  CHECK_FALSE(job.rating.choices[0].within_rating);
  CHECK(job.rating.choices[0].rating_max > 2.0);
  CHECK(job.verdict == Verdict::NeedsLargerCedRating);
}
