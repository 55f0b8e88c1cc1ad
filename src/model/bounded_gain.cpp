#include "cedplan/model/bounded_gain.hpp"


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

}  // namespace cedplan
