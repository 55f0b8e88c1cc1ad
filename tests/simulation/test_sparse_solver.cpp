// Above kSparseJacobianStates, lossless plain droop solves CVODE's Newton systems by a sparse
// Cholesky factorization (falling back to KLU's LU for a setup whose matrix is not positive
// definite, past the principal region); any loss or CED entry takes KLU. The two paths must give
// the same run: a conductance of 1e-13 B changes the dynamics far below the integration error and
// moves the run onto KLU.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {


// After a slip the angles spin and their final values are chaotic: only what is decided up to the
// slip (its time and lines) and the flow maxima are compared then.
void checkSameRun(const Network& lossless, const Scenario& scenario) {
  const Network lossy = withConductance(lossless, 1e-13);
  REQUIRE(lossless.isLossless());
  REQUIRE_FALSE(lossy.isLossless());
  const SimulationResult a = simulate(lossless, {}, scenario, accurateOptions());
  const SimulationResult b = simulate(lossy, {}, scenario, accurateOptions());
  REQUIRE(a.status == SimulationStatus::Ok);
  REQUIRE(b.status == SimulationStatus::Ok);
  CHECK(a.stats.sparse);
  CHECK(a.synchronization == b.synchronization);
  CHECK(a.slip.detected == b.slip.detected);
  CHECK(a.slip.lines == b.slip.lines);
  CHECK(a.slip.first_time == Approx(b.slip.first_time).margin(1e-6));
  CHECK(a.end_time == Approx(b.end_time).margin(1e-6));
  for (std::size_t l = 0; l < lossless.numLines(); ++l) {
    INFO("line " << lossless.line(LineIndex{l}).id);
    CHECK(a.lines[l].max_abs_flow == Approx(b.lines[l].max_abs_flow).margin(1e-7));
    if (!a.slip.detected) CHECK(a.lines[l].final_angle == Approx(b.lines[l].final_angle).margin(1e-6));
  }
  if (a.slip.detected) return;
  for (std::size_t k = 0; k < lossless.numBuses(); ++k)
    CHECK(a.buses[k].final_delta_omega == Approx(b.buses[k].final_delta_omega).margin(1e-6));
}


}  // namespace

TEST_CASE("sparse Cholesky and KLU give the same run of a lossless 90-bus mesh", "[sparse]") {
  const Network net = randomNetwork({90, 30, 0.2, true}, 31);
  REQUIRE(net.numBuses() - 1 > 60);
  std::mt19937_64 rng(9);
  const Injections before = scaledRandom(net, rng, 0.2);
  const Injections after = scaledRandom(net, rng, 0.2);
  checkSameRun(net, stepScenario(before, 1.0, after, 20.0));
}

TEST_CASE("sparse Cholesky and KLU give the same run through a phase slip", "[sparse]") {
  // At t = 1 s a load far beyond what its lines can carry appears at one passive bus (no
  // equilibrium, Theorem 3.1): its lines leave the principal region and slip.
  const Network net = randomNetwork({80, 20, 0.3, false}, 32);
  std::mt19937_64 rng(10);
  const Injections before = scaledRandom(net, rng, 0.2);
  Injections after = before;
  std::size_t bus = 1;
  while (net.bus(BusIndex{bus}).kind != BusKind::Network) ++bus;
  double capacity = 0.0;
  for (const Incidence& inc : net.incident(BusIndex{bus})) capacity += net.capacity(inc.line);
  after.pload[bus] += 2.0 * capacity;
  const SimulationResult r = simulate(net, {}, stepScenario(before, 1.0, after, 5.0), accurateOptions());
  REQUIRE(r.slip.detected);
  checkSameRun(net, stepScenario(before, 1.0, after, 5.0));
}
