#pragma once
// The tool's end state against an independent RK4 trace (reference_rk4.hpp): each line's angle
// (unwrapped from the same start), each end's peak |P|, each bus's final frequency. Shared by the
// Chapter 3 and Chapter 6 scenario tests; each states its own tolerances.
#include <catch2/catch.hpp>

#include "cedplan/model/network.hpp"
#include "cedplan/simulation/simulation_result.hpp"
#include "reference_rk4.hpp"

namespace cedplan::testing {

struct ReferenceTolerances {
  double angle = 0.0;      // rad, absolute
  double frequency = 0.0;  // rad/s, absolute
  double peak = 0.0;       // relative
};

inline void checkAgainstReference(const Network& net, const SimulationResult& r, const reference::Trace& tr,
                                  const ReferenceTolerances& tol) {
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    INFO("line " << line.id);
    CHECK(r.lines[l].final_angle == Approx(tr.delta[line.from.value()] - tr.delta[line.to.value()]).margin(tol.angle));
    CHECK(r.lines[l].max_abs_flow_from == Approx(tr.max_from[l]).epsilon(tol.peak));
    CHECK(r.lines[l].max_abs_flow_to == Approx(tr.max_to[l]).epsilon(tol.peak));
  }
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    INFO("bus " << net.bus(BusIndex{b}).id);
    CHECK(r.buses[b].final_delta_omega == Approx(tr.omega[b]).margin(tol.frequency));
  }
}

}  // namespace cedplan::testing
