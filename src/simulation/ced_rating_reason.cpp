#include "ced_rating_reason.hpp"

#include <algorithm>
#include <sstream>

namespace cedplan::rating_detail {

std::string formatPower(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

namespace {

std::string busName(const Network& network, BusIndex bus) { return "bus " + network.bus(bus).id; }

std::string range(double low, double high) { return "[" + formatPower(low) + ", " + formatPower(high) + "]"; }

std::string gammaNote(const ChoiceFacts& f) {
  return "; gamma_max = " + formatPower(f.ced.gamma_max) + " (eq. (157) bound " +
         formatPower(f.gamma_required) + " x margin " + formatPower(f.gamma_margin) + ")";
}

}  // namespace

std::string violations(const Network& network, const CedDutyReport& report,
                       const std::vector<std::size_t>& entries) {
  std::string out;
  const auto add = [&out](const std::string& part) { out += (out.empty() ? "" : " and ") + part; };
  for (const std::size_t j : entries) {
    const CedDuty& d = report.duties[j];
    const Bus& bus = network.bus(d.bus);
    if (d.within_rating) continue;
    if (d.supply_shortfall > rating_tolerance::kDutySlack)
      add(busName(network, d.bus) + " would need P_G = " + formatPower(d.pg_max_needed) +
          " > pg_max = " + formatPower(bus.pg_max) + " at point '" + d.supply_point + "'");
    if (d.sink_shortfall > rating_tolerance::kDutySlack)
      add(busName(network, d.bus) + " would need P_G = " + formatPower(d.pg_min_needed) +
          " < pg_min = " + formatPower(bus.pg_min) + " at point '" + d.sink_point + "'");
  }
  return out;
}

std::string choiceReason(const Network& network, const ChoiceFacts& f) {
  const Bus& bus = network.bus(f.duty.bus);
  const Line& line = network.line(f.duty.line);
  const std::string eps = formatPower(f.ced.epsilon);
  const std::string who = busName(network, f.duty.bus);
  const std::string needs = range(f.duty.pg_min_needed, f.duty.pg_max_needed);
  const std::string own = range(bus.pg_min, bus.pg_max);
  const std::string shared = f.symmetric ? " (shared by both CED ends of line " + line.id + ")" : "";
  std::string reason;
  if (f.duty.within_rating && f.ced.epsilon == f.design_epsilon) {
    const double ramp_start = (1.0 - f.ced.epsilon) * line.pmax;
    reason = "epsilon = " + eps + shared + " (design) keeps P_G of " + who + " within " + own + " (needs " +
             needs + " over " + std::to_string(f.duty.points_solved) +
             (f.duty.points_solved == 1 ? " point)" : " points)");
    reason += f.duty.max_abs_flow <= ramp_start
                  ? ": the constraint is never active (max |P(" + line.id +
                        ")| = " + formatPower(f.duty.max_abs_flow) + " <= ramp start " +
                        formatPower(ramp_start) + ")"
                  : ": the ramp is active (max |P(" + line.id + ")| = " + formatPower(f.duty.max_abs_flow) +
                        " > ramp start " + formatPower(ramp_start) + ")";
  } else if (f.duty.within_rating) {
    reason = "epsilon" + shared + " reduced from " + formatPower(f.design_epsilon) + " to " + eps +
             ": with " + formatPower(f.design_epsilon) + " " + f.violation_at_design + "; with " + eps + " " +
             who + " needs P_G in " + needs + ", within " + own;
  } else {
    const double rating_min = std::min(bus.pg_min, f.duty.pg_min_needed);
    const double rating_max = std::max(bus.pg_max, f.duty.pg_max_needed);
    reason = "no epsilon in " + range(f.epsilon_low, f.epsilon_high) + shared + " keeps P_G of " + who +
             " within " + own + ": with epsilon = " + eps +
             (f.ced.epsilon == f.design_epsilon ? " (the design's; no candidate needs less)"
                                                : ", the candidate needing the least extra rating,") +
             " it needs P_G in " + needs + " (most supplied at '" + f.duty.supply_point +
             "', most sunk at '" + f.duty.sink_point + "'), i.e. a rating of " +
             range(rating_min, rating_max);
  }
  if (f.duty.within_rating && !f.partner_violation.empty())
    reason += "; but no candidate keeps the other end within its rating: " + f.partner_violation;
  return reason + gammaNote(f);
}

}  // namespace cedplan::rating_detail
