#pragma once
// The SPEC's example networks built in code, so analysis tests do not depend on the YAML
// loader. tests/io checks that examples/*.yaml load to the same networks.
#include "cedplan/model/network.hpp"

namespace cedplan::testing {

[[nodiscard]] Network sixBusRadial();   // examples/six_bus_radial.yaml
[[nodiscard]] Network gridTied3();      // examples/grid_tied3.yaml
[[nodiscard]] Network star6();          // examples/star6.yaml
[[nodiscard]] Network sixBusMeshed();   // examples/six_bus_meshed.yaml

// Line index of the line with the given id (fails the test if absent).
[[nodiscard]] LineIndex lineId(const Network& network, const char* id);
[[nodiscard]] BusIndex busId(const Network& network, const char* id);

}  // namespace cedplan::testing
