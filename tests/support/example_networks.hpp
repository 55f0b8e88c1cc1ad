#pragma once
// The SPEC's example networks built in code, so analysis tests do not depend on the YAML
// loader. tests/io checks that examples/*.yaml load to the same networks.
#include "cedplan/model/network.hpp"

namespace cedplan::testing {

[[nodiscard]] Network sixBusRadial();   // examples/six_bus_radial.yaml
[[nodiscard]] Network gridTied3();      // examples/grid_tied3.yaml
[[nodiscard]] Network star6();          // examples/star6.yaml
[[nodiscard]] Network sixBusMeshed();   // examples/six_bus_meshed.yaml

// Two inverter buses "a" (R = 0.5) and "b" (R = 0.25), both D' = load_damping, P_G in [-1, 1],
// P_L in [0, 1], joined by line "a-b" with B = 3 and the given pmax: the closed forms of
// Theorem 3.2's rate (B V^2 cos(theta) (1/D_a + 1/D_b)) are checked on it.
[[nodiscard]] Network twoInverters(double load_damping, double pmax);

// Line index of the line with the given id (fails the test if absent).
[[nodiscard]] LineIndex lineId(const Network& network, const char* id);
[[nodiscard]] BusIndex busId(const Network& network, const char* id);

}  // namespace cedplan::testing
