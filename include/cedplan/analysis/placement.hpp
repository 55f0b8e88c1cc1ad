#pragma once
#include "cedplan/model/enum_names.hpp"
#include <string>
#include <vector>

#include "cedplan/model/ids.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// Definition 6.6: how a key line is enforced.
enum class Placement {
  Asymmetric,  // 6.6.A: CED at one end, plain droop (or infinite) bus at the other
  Symmetric,   // 6.6.B: CED at both ends, each assigned to the other
};

enum class PlacementPolicy { Auto, Asymmetric, Symmetric };

template <>
struct EnumNames<Placement> {
  static constexpr std::array<EnumName<Placement>, 2> entries{{{Placement::Asymmetric, "asymmetric"}, {Placement::Symmetric, "symmetric"}}};
};
template <>
struct EnumNames<PlacementPolicy> {
  static constexpr std::array<EnumName<PlacementPolicy>, 3> entries{{{PlacementPolicy::Auto, "auto"}, {PlacementPolicy::Asymmetric, "asymmetric"}, {PlacementPolicy::Symmetric, "symmetric"}}};
};

// One CED inverter: bus k with sigma(k) = partner, enforcing `line`.
struct CedAssignment {
  BusIndex bus;
  LineIndex line;
  Placement placement = Placement::Asymmetric;
  BusIndex partner;
};

// A way to deploy one key line: the CED end (for symmetric, the from end; the to end is its
// mirror) and the placement.
struct DeployOption {
  BusIndex ced_end;
  Placement placement = Placement::Asymmetric;
};

// Definitions 6.2, 6.6: the allowed deployments of key line `line` given the whole key set.
// A CED bus enforces exactly one line, so it must be an inverter incident to no other key line;
// the far end of an asymmetric line must be a plain droop inverter or an infinite bus.
[[nodiscard]] std::vector<DeployOption> deployOptions(const Network& network, const KeyLineSet& key,
                                                      LineIndex line, PlacementPolicy policy);

// Why key line `line` has no allowed deployment under `policy` (empty if it has one).
[[nodiscard]] std::string whyNotDeployable(const Network& network, const KeyLineSet& key,
                                           LineIndex line, PlacementPolicy policy);

// The CED assignments of one deploy option (one entry, or two for symmetric).
[[nodiscard]] std::vector<CedAssignment> assignmentsFor(const Network& network, LineIndex line,
                                                        const DeployOption& option);

// Independent check of Definition 6.6 on a finished assignment; returns every violation.
[[nodiscard]] std::vector<std::string> placementViolations(const Network& network,
                                                           const KeyLineSet& key,
                                                           const std::vector<CedAssignment>& ced);

}  // namespace cedplan
