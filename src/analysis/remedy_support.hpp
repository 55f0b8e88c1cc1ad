#pragma once
// Helpers shared by the remedy searches (include/cedplan/analysis/remedies.hpp).
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "cedplan/analysis/remedies.hpp"

namespace cedplan::remedy_detail {

// R of an added inverter when the network has none to copy: the dissertation's examples' pi/10.
inline constexpr double kDefaultDroopGain = std::numbers::pi / 10.0;
// An uprated line whose pmax would reach its capacity gets B so that pmax is this share of the
// new B*V*V (Lemma 3.4 needs pmax < C strictly; 0.9 is the top of the generator's pmax fractions).
inline constexpr double kUpratedPmaxShareOfCapacity = 0.9;

// Outward rounding to a multiple of `step`.
// A multiple of `step`, as the double nearest the decimal where 1/step is a whole number (5.01,
// not 5.010000000000001: dividing by 10000 rounds once, multiplying by 1e-4 twice).
[[nodiscard]] inline double stepMultiple(double k, double step) {
  const double inverse = std::round(1.0 / step);
  return (std::abs(1.0 / step - inverse) <= 1e-9 * inverse ? k / inverse : k * step) + 0.0;
}
[[nodiscard]] inline double roundUp(double x, double step) { return stepMultiple(std::ceil(x / step), step); }
[[nodiscard]] inline double roundDown(double x, double step) { return stepMultiple(std::floor(x / step), step); }

// A number for a `why` line: 4 decimals.
[[nodiscard]] std::string number(double x);

// The droop gain an added inverter gets: the median R of the network's inverters.
[[nodiscard]] double typicalDroopGain(const Network& network);

// `network` with `bus` given the rating [pg_min, pg_max] (converted to an inverter with gain R
// when it is a network bus).
struct BusChange {
  BusIndex bus;
  double pg_min = 0.0;
  double pg_max = 0.0;
  double droop_gain = 0.0;  // used only when the bus becomes an inverter
};
[[nodiscard]] Network withBusChanges(const Network& network, const std::vector<BusChange>& changes);

// The design found no deployable key set, or its given key set cannot be deployed.
[[nodiscard]] bool keySetUndeployable(const Design& design);

// The total excess of every inverter's duty bound over its rating, beyond the bound's tolerance.
[[nodiscard]] double totalExcess(const Network& network, const DutyBounds& duties, const DutyBoundOptions& options);

}  // namespace cedplan::remedy_detail
