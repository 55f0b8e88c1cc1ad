#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

Network withConductance(const Network& net, double g_over_b) {
  std::vector<Line> lines = net.lines();
  for (Line& l : lines) l.conductance = g_over_b * l.susceptance;
  return Network(net.name(), net.buses(), lines);
}

// CED at the from end of every other line whose from end is an inverter not yet used, with
// pmax and ramp such that random states fall on all three pieces of eq. (138).
ControlConfiguration someCed(const Network& net) {
  ControlConfiguration control;
  std::vector<bool> used(net.numBuses(), false);
  for (std::size_t l = 0; l < net.numLines(); l += 2) {
    const Line& line = net.line(LineIndex{l});
    if (net.bus(line.from).kind != BusKind::Inverter || used[line.from.value()]) continue;
    used[line.from.value()] = true;
    control.ced.push_back({line.from, LineIndex{l}, 7.5, 0.6});
  }
  return control;
}

// Compares the analytic Jacobian with central differences of the right-hand side.
void checkJacobian(const Network& net, const ControlConfiguration& control, std::uint64_t seed) {
  DroopDynamics dynamics(net, control);
  std::mt19937_64 rng(seed);
  dynamics.setInputs(randomInjections(net, rng));
  const std::size_t n = dynamics.numStates();
  std::uniform_real_distribution<double> angle(-1.2, 1.2);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> y(n);
    for (double& v : y) v = angle(rng);
    const JacobianPattern& p = dynamics.jacobianPattern();
    std::vector<double> values(p.column.size());
    dynamics.jacobianValues(y, values);
    std::vector<double> dense(n * n, 0.0);
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t k = p.row_start[r]; k < p.row_start[r + 1]; ++k) dense[r * n + p.column[k]] = values[k];
    const double h = 1e-6;
    std::vector<double> plus(n), minus(n);
    for (std::size_t c = 0; c < n; ++c) {
      std::vector<double> yp = y, ym = y;
      yp[c] += h;
      ym[c] -= h;
      dynamics.derivative(yp, plus);
      dynamics.derivative(ym, minus);
      for (std::size_t r = 0; r < n; ++r) {
        double row_scale = 0.0;
        for (std::size_t j = 0; j < n; ++j) row_scale = std::max(row_scale, std::abs(dense[r * n + j]));
        const double fd = (plus[r] - minus[r]) / (2.0 * h);
        INFO("row " << r << " col " << c << " analytic " << dense[r * n + c] << " fd " << fd);
        // Central differences are exact to ~h^2 |f'''| ~ 1e-12 of the row scale.
        CHECK(std::abs(fd - dense[r * n + c]) <= 1e-6 * row_scale);
      }
    }
  }
}

}  // namespace

TEST_CASE("Jacobian equals finite differences: lossless droop", "[jacobian]") {
  checkJacobian(randomNetwork({10, 5, 0.3, false}, 11), {}, 1);
  checkJacobian(randomNetwork({8, 3, 0.3, true}, 12), {}, 2);
}

TEST_CASE("Jacobian equals finite differences: lossy lines", "[jacobian]") {
  checkJacobian(withConductance(randomNetwork({10, 5, 0.3, false}, 13), 0.3), {}, 3);
  checkJacobian(withConductance(randomNetwork({8, 3, 0.3, true}, 14), 0.2), {}, 4);
}

TEST_CASE("Jacobian equals finite differences: CED lines, lossless and lossy", "[jacobian]") {
  const Network net = randomNetwork({12, 6, 0.2, true}, 15);
  const ControlConfiguration control = someCed(net);
  REQUIRE(control.ced.size() >= 2);
  checkJacobian(net, control, 5);
  checkJacobian(withConductance(net, 0.25), control, 6);
}

TEST_CASE("Jacobian pattern is a weighted Laplacian pattern: diagonal plus neighbours", "[jacobian]") {
  const Network net = randomNetwork({10, 4, 0.3, true}, 16);
  const DroopDynamics dynamics(net, {});
  const JacobianPattern& p = dynamics.jacobianPattern();
  REQUIRE(p.row_start.size() == dynamics.numStates() + 1);
  std::size_t off_diagonal = 0;
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    if (net.bus(line.from).kind != BusKind::Infinite && net.bus(line.to).kind != BusKind::Infinite) off_diagonal += 2;
  }
  CHECK(p.column.size() == dynamics.numStates() + off_diagonal);  // generator adds no parallel lines
}
