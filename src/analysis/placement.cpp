#include "cedplan/analysis/placement.hpp"

#include <string>

namespace cedplan {

namespace {

std::size_t keyDegree(const Network& network, const KeyLineSet& key, BusIndex bus) {
  std::size_t n = 0;
  for (const Incidence& inc : network.incident(bus))
    if (key.contains(inc.line)) ++n;
  return n;
}

// A bus can host the CED inverter of a key line if it is an inverter and that line is its
// only key line (each CED inverter enforces exactly one line, and the far end of every other
// key line at the bus would need it to be plain droop).
bool canBeCed(const Network& network, const KeyLineSet& key, BusIndex bus) {
  return network.bus(bus).kind == BusKind::Inverter && keyDegree(network, key, bus) == 1;
}

// The far end of an asymmetric line: a plain droop inverter, or an infinite bus (1/D = 0).
bool canBeDroopEnd(const Network& network, BusIndex bus) {
  return network.bus(bus).kind != BusKind::Network;
}

std::string busLabel(const Network& network, BusIndex bus) { return "bus " + network.bus(bus).id; }

std::string cedRefusal(const Network& network, const KeyLineSet& key, BusIndex bus) {
  const Bus& b = network.bus(bus);
  if (b.kind != BusKind::Inverter)
    return busLabel(network, bus) + " is a " + toString(b.kind) + " bus and cannot host a CED inverter";
  return busLabel(network, bus) + " is incident to " + std::to_string(keyDegree(network, key, bus)) +
         " key lines, so it can only be their droop end";
}

}  // namespace

// Definitions 6.2, 6.6
std::vector<DeployOption> deployOptions(const Network& network, const KeyLineSet& key, LineIndex line,
                                        PlacementPolicy policy) {
  const Line& l = network.line(line);
  std::vector<DeployOption> options;
  if (policy != PlacementPolicy::Symmetric) {
    for (const auto& [ced, far] : {std::pair{l.from, l.to}, std::pair{l.to, l.from}})
      if (canBeCed(network, key, ced) && canBeDroopEnd(network, far))
        options.push_back({ced, Placement::Asymmetric});
  }
  if (policy != PlacementPolicy::Asymmetric && canBeCed(network, key, l.from) &&
      canBeCed(network, key, l.to))
    options.push_back({l.from, Placement::Symmetric});
  return options;
}

std::string whyNotDeployable(const Network& network, const KeyLineSet& key, LineIndex line,
                             PlacementPolicy policy) {
  if (!deployOptions(network, key, line, policy).empty()) return {};
  const Line& l = network.line(line);
  const bool from_ok = canBeCed(network, key, l.from);
  const bool to_ok = canBeCed(network, key, l.to);
  std::string why = "key line " + l.id + " cannot be deployed (" + toString(policy) + " placement): ";
  if (policy == PlacementPolicy::Symmetric) {
    why += "symmetric placement needs CED inverters at both ends, but ";
    why += !from_ok ? cedRefusal(network, key, l.from) : cedRefusal(network, key, l.to);
    return why;
  }
  if (!from_ok && !to_ok)
    return why + cedRefusal(network, key, l.from) + ", and " + cedRefusal(network, key, l.to);
  const BusIndex ced = from_ok ? l.from : l.to;
  const BusIndex far = from_ok ? l.to : l.from;
  why += busLabel(network, ced) + " could host the CED inverter, but its far end " + busLabel(network, far) +
         " is a network bus (Definition 6.6 needs a droop inverter or infinite bus there)";
  if (policy == PlacementPolicy::Auto) why += ", and " + cedRefusal(network, key, far);
  return why;
}

std::vector<CedAssignment> assignmentsFor(const Network& network, LineIndex line, const DeployOption& option) {
  const BusIndex partner = network.otherEnd(line, option.ced_end);
  std::vector<CedAssignment> out{{option.ced_end, line, option.placement, partner}};
  if (option.placement == Placement::Symmetric) out.push_back({partner, line, option.placement, option.ced_end});
  return out;
}

// Definition 6.6, checked directly on the assignment sigma.
std::vector<std::string> placementViolations(const Network& network, const KeyLineSet& key,
                                             const std::vector<CedAssignment>& ced) {
  std::vector<std::string> problems;
  std::vector<const CedAssignment*> sigma(network.numBuses(), nullptr);
  for (const CedAssignment& a : ced) {
    const Line& l = network.line(a.line);
    const std::string where = "CED at bus " + network.bus(a.bus).id + " on line " + l.id;
    if (!key.contains(a.line)) problems.push_back(where + ": the line is not a key line");
    if (!((l.from == a.bus && l.to == a.partner) || (l.to == a.bus && l.from == a.partner)))
      problems.push_back(where + ": the partner is not the line's other end");
    if (network.bus(a.bus).kind != BusKind::Inverter) problems.push_back(where + ": the bus is not an inverter");
    if (sigma[a.bus.value()] != nullptr) problems.push_back(where + ": the bus already enforces another line");
    sigma[a.bus.value()] = &a;
  }
  for (const CedAssignment& a : ced) {
    const std::string where = "CED at bus " + network.bus(a.bus).id + " on line " + network.line(a.line).id;
    const CedAssignment* partner = sigma[a.partner.value()];
    const BusKind partner_kind = network.bus(a.partner).kind;
    if (partner == nullptr) {
      if (partner_kind == BusKind::Network)
        problems.push_back(where + ": partner bus " + network.bus(a.partner).id + " is a network bus (case 1)");
      if (a.placement != Placement::Asymmetric)
        problems.push_back(where + ": marked symmetric but the partner is not CED");
    } else if (partner->partner != a.bus || partner->line != a.line) {
      problems.push_back(where + ": partner bus " + network.bus(a.partner).id +
                         " is CED for another line (case 4)");
    } else if (a.placement != Placement::Symmetric) {
      problems.push_back(where + ": both ends are CED but the placement is not marked symmetric");
    }
  }
  for (const LineIndex l : key.lines()) {
    std::size_t enforcers = 0;
    for (const CedAssignment& a : ced)
      if (a.line == l) ++enforcers;
    if (enforcers == 0) problems.push_back("key line " + network.line(l).id + " has no CED inverter");
  }
  return problems;
}

}  // namespace cedplan
