#include "cedplan/model/bounded_gain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cedplan {

// eq. (138)
double boundedGain(double abs_flow, double pmax, double gamma_max, double epsilon) {
  const double ramp_start = (1.0 - epsilon) * pmax;
  if (abs_flow <= ramp_start) return 1.0;
  if (abs_flow >= pmax) return gamma_max;
  return 1.0 + (gamma_max - 1.0) * (abs_flow - ramp_start) / (epsilon * pmax);
}

double boundedGainSlope(double abs_flow, double pmax, double gamma_max, double epsilon) {
  const double ramp_start = (1.0 - epsilon) * pmax;
  if (abs_flow < ramp_start || abs_flow >= pmax) return 0.0;
  return (gamma_max - 1.0) / (epsilon * pmax);
}

// Chapter 4, eq. (51) (our restatement, see the header)
double barrierGain(double abs_flow, double pmax, double epsilon, double c) {
  const double ramp_start = (1.0 - epsilon) * pmax;
  if (abs_flow <= ramp_start) return 1.0;
  if (!(abs_flow < pmax)) return std::numeric_limits<double>::infinity();
  return 1.0 + c * (abs_flow - ramp_start) / (pmax - abs_flow);
}

double barrierGainSlope(double abs_flow, double pmax, double epsilon, double c) {
  const double ramp_start = (1.0 - epsilon) * pmax;
  if (abs_flow < ramp_start) return 0.0;
  if (!(abs_flow < pmax)) return std::numeric_limits<double>::infinity();
  const double gap = pmax - abs_flow;
  return c * epsilon * pmax / (gap * gap);
}

double cedGain(const CedControl& ced, double abs_flow, double limit) {
  return ced.law == CedLaw::SingleLine ? boundedGain(abs_flow, limit, ced.gamma_max, ced.epsilon)
                                       : barrierGain(abs_flow, limit, ced.epsilon, ced.barrier_c);
}

double cedGainSlope(const CedControl& ced, double abs_flow, double limit) {
  return ced.law == CedLaw::SingleLine ? boundedGainSlope(abs_flow, limit, ced.gamma_max, ced.epsilon)
                                       : barrierGainSlope(abs_flow, limit, ced.epsilon, ced.barrier_c);
}

double cedFlowLimit(const Network& network, LineIndex line, BusIndex ced_end) {
  const Line& l = network.line(line);
  if (!(l.conductance > 0.0)) return l.pmax;
  const double g = l.conductance;
  const double b = l.susceptance;
  const double v_k = network.bus(ced_end).voltage;
  const double v_m = network.bus(network.otherEnd(line, ced_end)).voltage;
  const double a = v_k * v_m;
  // The far end m sends P(m,k) = G V_m^2 - a (G cos phi - B sin phi) at phi = delta_m - delta_k:
  // a |Y| sin(phi - atan2(G, B)) = pmax - G V_m^2.
  const double ratio = (l.pmax - g * v_m * v_m) / (a * std::hypot(g, b));
  const double phi = std::atan2(g, b) + std::asin(std::clamp(ratio, -1.0, 1.0));
  const double own = l.pmax - g * (v_k * v_k + v_m * v_m - 2.0 * a * std::cos(phi));
  return std::clamp(own, 0.0, l.pmax);
}

}  // namespace cedplan
