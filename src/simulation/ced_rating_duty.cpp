// Steady-state duty of the CED inverters of a configuration over a set of operating points.
#include <algorithm>
#include <cmath>
#include <limits>

#include "cedplan/simulation/ced_rating.hpp"
#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"

namespace cedplan {

namespace {

bool wellFormed(const Network& network, const Injections& inputs) {
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  return inputs.pref.size() == network.numBuses() && inputs.pload.size() == network.numBuses() &&
         finite(inputs.pref) && finite(inputs.pload);
}

CedDuty emptyDuty(const CedControl& ced) {
  CedDuty duty;
  duty.bus = ced.bus;
  duty.line = ced.line;
  duty.pg_max_needed = -std::numeric_limits<double>::infinity();
  duty.pg_min_needed = std::numeric_limits<double>::infinity();
  return duty;
}

void record(CedDuty& duty, double pg, double abs_flow, const std::string& point) {
  if (pg > duty.pg_max_needed) {
    duty.pg_max_needed = pg;
    duty.supply_point = point;
  }
  if (pg < duty.pg_min_needed) {
    duty.pg_min_needed = pg;
    duty.sink_point = point;
  }
  duty.max_abs_flow = std::max(duty.max_abs_flow, abs_flow);
  ++duty.points_solved;
}

// Compare with the bus's range; with no solved point there is nothing to exceed.
void finish(const Network& network, CedDuty& duty) {
  if (duty.points_solved == 0) {
    duty.pg_max_needed = duty.pg_min_needed = 0.0;
    return;
  }
  const Bus& bus = network.bus(duty.bus);
  duty.supply_shortfall = std::max(0.0, duty.pg_max_needed - bus.pg_max);
  duty.sink_shortfall = std::max(0.0, bus.pg_min - duty.pg_min_needed);
  duty.within_rating = duty.supply_shortfall <= rating_tolerance::kDutySlack &&
                       duty.sink_shortfall <= rating_tolerance::kDutySlack;
}

}  // namespace

// Definition 6.7 configuration with the bounded gain of eq. (138); P_G from the power balance.
CedDutyReport cedDuties(const Network& network, const ControlConfiguration& control,
                        const std::vector<RangePoint>& points) {
  CedDutyReport report;
  report.problems = controlProblems(network, control);
  if (!report.problems.empty()) return report;

  for (const CedControl& ced : control.ced) report.duties.push_back(emptyDuty(ced));
  DroopDynamics dynamics(network, control);
  std::vector<double> state(dynamics.numStates(), 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RangePoint& point = points[i];
    if (!wellFormed(network, point.inputs)) {
      report.unsolved_points.push_back(i);
      report.problems.push_back("point '" + point.name +
                                "': inputs need one finite P_Ref and P0_L per bus (" +
                                std::to_string(network.numBuses()) + " buses)");
      continue;
    }
    const Equilibrium eq = findEquilibrium(network, control, point.inputs);
    if (!eq.converged()) {
      report.unsolved_points.push_back(i);
      report.problems.push_back("point '" + point.name + "': no steady state under the CED configuration (" +
                                toString(eq.status) + ": " + eq.message + ")");
      continue;
    }
    dynamics.setInputs(point.inputs);
    for (std::size_t s = 0; s < state.size(); ++s) state[s] = eq.angles[dynamics.busOf(s).value()];
    for (std::size_t j = 0; j < control.ced.size(); ++j) {
      const CedControl& ced = control.ced[j];
      const LineFlow flow = dynamics.flow(ced.line, state);
      const double p = network.line(ced.line).from == ced.bus ? flow.from_end : flow.to_end;
      record(report.duties[j], dynamics.generation(ced.bus, state, eq.frequency), std::abs(p), point.name);
    }
  }
  for (CedDuty& duty : report.duties) finish(network, duty);
  return report;
}

}  // namespace cedplan
