// Remedies for a design without a deployable key set (include/cedplan/analysis/remedies.hpp):
// add_ced_inverter and uprate_line.
#include <algorithm>
#include <cmath>

#include "cedplan/analysis/remedies.hpp"
#include "remedy_support.hpp"

namespace cedplan {

using namespace remedy_detail;

namespace {

std::string busName(const Network& network, BusIndex bus) { return "bus " + network.bus(bus).id; }

// One bus set with the ratings its added inverters settled at, and the design that uses them.
struct Settled {
  std::vector<BusChange> changes;
  Design design;
  DutyBounds duties;
  double added_range = 0.0;  // sum of the added ratings' widths
  std::size_t passes = 0;
};

// The fixed point of the added inverters' ratings (Lemma 6.2's assumption for them): design,
// bound the duties, widen each added rating to its duty bound (rounded outward), until the
// design is valid and every added inverter's duty bound lies within its rating. Ratings only
// widen, so the flow bounds only grow: a pass whose design is not valid ends the attempt.
// The added ratings so far, for a note: "bus 38 [-4.0190, 4.0190]".
std::string ratingList(const Network& network, const std::vector<BusChange>& changes) {
  std::string out;
  for (const BusChange& c : changes)
    out += (out.empty() ? "" : ", ") + busName(network, c.bus) + " [" + number(c.pg_min) + ", " + number(c.pg_max) + "]";
  return out;
}

// `why_not`: when nullopt, why the ratings did not settle (for the remedies' note).
std::optional<Settled> settleAddedRatings(const Network& network, const DesignOptions& options,
                                          const std::vector<BusIndex>& buses, const RemedyOptions& remedy_options,
                                          std::size_t& designs, std::string* why_not = nullptr) {
  const double gain = typicalDroopGain(network);
  Settled s;
  const auto fail = [&](std::string why) -> std::optional<Settled> {
    if (why_not != nullptr) *why_not = std::move(why);
    return std::nullopt;
  };
  for (const BusIndex b : buses) s.changes.push_back({b, network.bus(b).pg_min, network.bus(b).pg_max, gain});
  for (s.passes = 1; s.passes <= remedy_options.max_duty_iterations; ++s.passes) {
    if (remedy_options.progress.stopRequested())
      return fail("the rating search stopped at the time limit with " + ratingList(network, s.changes));
    const Network converted = withBusChanges(network, s.changes);
    // The added ratings only widen from the buses' present ones: the range box only grows, and a
    // state with Δω = 0 stays an equilibrium (P_G = P_Ref), so every witness of `network`
    // (lp-method.md §6) is one of `converted`.
    DesignOptions converted_options = options;
    if (options.search.known_forced_network == &network) converted_options.search.known_forced_network = &converted;
    s.design = designConfiguration(converted, converted_options);
    ++designs;
    if (!s.design.valid)
      return fail(s.passes == 1 ? "the design with them is not valid"
                                : "rated at their duty bounds, " + ratingList(network, s.changes) +
                                      ", the wider range leaves no valid design");
    s.duties = boundInverterDuties(converted, controlFromDesign(s.design), remedy_options.duty);
    if (s.duties.status != DutyBoundsStatus::Ok) return fail("their worst-case duties could not be bounded");
    bool widened = false;
    for (BusChange& c : s.changes) {
      const InverterDuty* d = s.duties.find(c.bus);
      if (d == nullptr) return fail(busName(network, c.bus) + " serves no key line in the design");
      if (!withinDutyTolerance(d->supply.bound - c.pg_max, c.pg_max, remedy_options.duty)) {
        c.pg_max = roundUp(d->supply.bound, remedy_options.rating_step);
        widened = true;
      }
      if (!withinDutyTolerance(c.pg_min - d->sink.bound, c.pg_min, remedy_options.duty)) {
        c.pg_min = roundDown(d->sink.bound, remedy_options.rating_step);
        widened = true;
      }
    }
    if (!widened) {
      s.added_range = 0.0;
      for (const BusChange& c : s.changes)
        s.added_range += (c.pg_max - c.pg_min) - (network.bus(c.bus).pg_max - network.bus(c.bus).pg_min);
      return s;
    }
  }
  return fail("the ratings do not settle: each pass widens them to their duty bounds, which grow with them (after " +
              std::to_string(remedy_options.max_duty_iterations) + " passes " + ratingList(network, s.changes) + ")");
}

// The remedies of a settled bus set: the line each added inverter serves in its design.
std::vector<Remedy> addedInverters(const Network& network, const Settled& s) {
  std::vector<Remedy> out;
  for (const BusChange& c : s.changes) {
    Remedy r;
    r.kind = RemedyKind::AddCedInverter;
    r.bus = c.bus;
    r.pg_min = c.pg_min;
    r.pg_max = c.pg_max;
    r.droop_gain = c.droop_gain;
    r.enforces_line = false;
    for (const CedDesign& d : s.design.ced)
      if (d.assignment.bus == c.bus) {
        r.line = d.assignment.line;
        r.enforces_line = true;
      }
    if (!r.line)
      for (const Incidence& inc : network.incident(c.bus))
        if (s.design.key.contains(inc.line)) r.line = inc.line;
    const InverterDuty* d = s.duties.find(c.bus);
    const std::string role = !r.line ? std::string("on no key line")
                             : r.enforces_line ? "enforcing key line " + network.line(*r.line).id
                                               : "as the droop end of key line " + network.line(*r.line).id;
    r.why = "add a CED-capable inverter at " + busName(network, c.bus) +
            (r.line ? " (line " + network.line(*r.line).id + ")" : std::string()) + ": " + busName(network, c.bus) +
            " is a network bus; an inverter there (R " + number(c.droop_gain) + ") " + role +
            " makes the key set deployable; its worst-case duty is [" + number(d->sink.bound) + ", " +
            number(d->supply.bound) + "], so it is rated [" + number(c.pg_min) + ", " + number(c.pg_max) + "]";
    out.push_back(std::move(r));
  }
  return out;
}

// The network-bus ends of the forced lines (each needs an added inverter) and the forced lines
// that no key set containing them all deploys even with an inverter at every network bus.
struct ForcedNeeds {
  std::vector<BusIndex> buses;
  std::vector<LineIndex> crowded;
};

ForcedNeeds forcedNeeds(const Network& network, const DesignOptions& options, const std::vector<BusIndex>& passive,
                        double gain) {
  ForcedNeeds needs;
  const KeyLineSet forced = forcedKeyLines(network, options.search);
  std::vector<BusChange> every;
  for (const BusIndex b : passive) every.push_back({b, network.bus(b).pg_min, network.bus(b).pg_max, gain});
  const Network all_inverters = withBusChanges(network, every);
  for (const LineIndex l : forced.lines()) {
    for (const BusIndex b : {network.line(l).from, network.line(l).to})
      if (network.bus(b).kind == BusKind::Network && std::find(needs.buses.begin(), needs.buses.end(), b) == needs.buses.end())
        needs.buses.push_back(b);
    if (deployOptions(all_inverters, forced, l, PlacementPolicy::Auto).empty()) needs.crowded.push_back(l);
  }
  std::sort(needs.buses.begin(), needs.buses.end());
  return needs;
}

std::string lineList(const Network& network, const std::vector<LineIndex>& lines) {
  std::string out = lines.size() == 1 ? "line " : "lines ";
  for (std::size_t i = 0; i < lines.size(); ++i) out += (i == 0 ? "" : ", ") + network.line(lines[i]).id;
  return out;
}

std::string busList(const Network& network, const std::vector<BusIndex>& buses) {
  std::string out;
  for (std::size_t i = 0; i < buses.size(); ++i) out += (i == 0 ? "" : ", ") + network.bus(buses[i]).id;
  return out;
}

// The next k-subset of {0..n-1} in lexicographic order; false after the last.
bool nextSubset(std::vector<std::size_t>& pick, std::size_t n) {
  const std::size_t k = pick.size();
  for (std::size_t i = k; i-- > 0;) {
    if (pick[i] < n - k + i) {
      ++pick[i];
      for (std::size_t j = i + 1; j < k; ++j) pick[j] = pick[j - 1] + 1;
      return true;
    }
  }
  return false;
}

}  // namespace

// Definitions 6.2, 6.6: both ends of a deployed key line are inverters (or the far end infinite)
RemedySearch addInverterRemedies(const Network& network, const DesignOptions& options,
                                 const RemedyOptions& remedy_options) {
  RemedySearch out;
  std::vector<BusIndex> passive;
  for (std::size_t b = 0; b < network.numBuses(); ++b)
    if (network.bus(BusIndex{b}).kind == BusKind::Network) passive.push_back(BusIndex{b});
  const double gain = typicalDroopGain(network);
  const std::optional<double> loop_limit =
      remedy_options.bus_set_time_limit ? remedy_options.bus_set_time_limit
      : options.search.time_limit || options.search.search_budget
          ? std::nullopt
          : std::optional<double>(options.search.default_time_limit);
  const Progress loop_progress = loop_limit ? remedy_options.progress.withTimeLimit(*loop_limit) : remedy_options.progress;
  const auto interrupted = [&] { return remedy_options.progress.stopRequested() || options.search.progress.stopRequested(); };
  const auto stopped = [&] { return loop_progress.stopRequested() || interrupted(); };
  const std::size_t largest = std::min(remedy_options.max_added_inverters, passive.size());
  std::string deploy_note;  // the first bus set that deploys a key set but whose ratings do not settle
  // Every satisficing set contains the forced lines (with the present ratings the bounds are
  // unchanged), so each of their network-bus ends needs an added inverter; a forced line whose
  // ends both carry other forced lines is deployed by no key set whatever is added.
  const ForcedNeeds needs = forcedNeeds(network, options, passive, gain);
  if (!needs.crowded.empty()) {
    out.note = "no added inverter makes a satisficing key set deployable: every satisficing set contains " +
               lineList(network, needs.crowded) +
               ", whose ends both carry other lines every satisficing set contains (a CED inverter enforces "
               "exactly one line, Definition 6.6)";
    return out;
  }
  if (needs.buses.size() > largest) {
    out.note = "every satisficing set needs added inverters at " + std::to_string(needs.buses.size()) +
               " network buses (" + busList(network, needs.buses) + ", the network-bus ends of its forced lines), more than " +
               std::to_string(remedy_options.max_added_inverters) + " (max_added_inverters)";
    return out;
  }
  std::vector<BusIndex> others;  // the passive buses that are not needed
  for (const BusIndex b : passive)
    if (std::find(needs.buses.begin(), needs.buses.end(), b) == needs.buses.end()) others.push_back(b);
  for (std::size_t k = std::max<std::size_t>(1, needs.buses.size()); k <= largest; ++k) {
    std::optional<Settled> best;
    std::vector<std::size_t> pick(k - needs.buses.size());
    if (pick.size() > others.size()) break;
    for (std::size_t i = 0; i < pick.size(); ++i) pick[i] = i;
    do {
      if (out.bus_sets_tried >= remedy_options.max_bus_sets || stopped()) {
        out.complete = false;
        break;
      }
      ++out.bus_sets_tried;
      std::vector<BusIndex> buses = needs.buses;
      for (const std::size_t i : pick) buses.push_back(others[i]);
      std::sort(buses.begin(), buses.end());
      // With their present ratings the flow bounds, and so the satisficing sets, are unchanged:
      // only deployability is new. Wider ratings can only lose satisficing sets (the bounds are
      // monotone in the box), so a set that deploys nothing here cannot be made to.
      std::vector<BusChange> plain;
      for (const BusIndex b : buses) plain.push_back({b, network.bus(b).pg_min, network.bus(b).pg_max, gain});
      const Network converted = withBusChanges(network, plain);
      // At its bus's present rating an added inverter leaves the range box as it was, and a
      // state with Δω = 0 (every witness, lp-method.md §6) an equilibrium: P_G = P_Ref there. So
      // the witnessed lines of `network` are needed in `converted` too.
      DesignOptions converted_options = options;
      if (options.search.known_forced_network == &network) converted_options.search.known_forced_network = &converted;
      const KeySelection selection = selectKeySet(converted, converted_options);
      const bool deploys = selection.outcome == KeySelectionOutcome::Chosen ||
                           (selection.outcome == KeySelectionOutcome::Given && selection.deployment.deployable());
      if (!deploys) continue;
      std::string why_not;
      std::optional<Settled> settled = settleAddedRatings(network, options, buses, remedy_options, out.designs, &why_not);
      if (!settled && deploy_note.empty())
        deploy_note = std::string(buses.size() == 1 ? "an inverter at bus " : "inverters at buses ") +
                      busList(network, buses) + (buses.size() == 1 ? " makes " : " make ") +
                      lineList(network, selection.deployment.key.lines()) +
                      (buses.size() == 1 ? " deployable at its present rating, but " : " deployable at their present ratings, but ") +
                      why_not;
      if (settled && (!best || settled->added_range < best->added_range - remedy_options.rating_step))
        best = std::move(settled);
    } while (nextSubset(pick, others.size()));
    if (best) {
      out.remedies = addedInverters(network, *best);
      return out;
    }
    if (!out.complete) break;
  }
  // Past max_bus_sets or the loop's time limit (not on a stop request): the passive ends of the smallest satisficing key
  // set shown by the design, which deploy it if anything does for that set; not proven smallest.
  if (!out.complete && !interrupted()) {
    const KeySelection shown = selectKeySet(network, options);
    std::vector<BusIndex> ends;
    for (const LineIndex l : shown.deployment.key.lines())
      for (const BusIndex b : {network.line(l).from, network.line(l).to})
        if (network.bus(b).kind == BusKind::Network && std::find(ends.begin(), ends.end(), b) == ends.end())
          ends.push_back(b);
    std::sort(ends.begin(), ends.end());
    if (!ends.empty() && ends.size() <= remedy_options.max_added_inverters)
      if (const std::optional<Settled> settled =
              settleAddedRatings(network, options, ends, remedy_options, out.designs)) {
        out.remedies = addedInverters(network, *settled);
        out.note = "the passive ends of the smallest satisficing key set; not proven the smallest bus set (" +
                   std::to_string(out.bus_sets_tried) + " sets tried before max_bus_sets)";
        return out;
      }
  }
  out.note = passive.empty() ? "the network has no passive bus to add an inverter at"
             : !out.complete ? "no bus set found within the limits (" + std::to_string(out.bus_sets_tried) + " tried)"
                             : "no set of at most " + std::to_string(largest) +
                                   " added inverters makes a satisficing key set deployable";
  if (!deploy_note.empty()) out.note = deploy_note + " (" + out.note + ")";
  return out;
}

// Lemma 3.4 (pmax < B*V*V) and Theorem 5.1 with the deployable lines of the shown key set
std::vector<Remedy> uprateRemedies(const Network& network, const DesignOptions& options, const Design& design,
                                   const RemedyOptions& remedy_options) {
  std::vector<Line> lines = network.lines();
  std::vector<bool> uprated(lines.size(), false);
  const auto vv = [&](const Line& l) { return network.bus(l.from).voltage * network.bus(l.to).voltage; };
  const auto uprate = [&](std::size_t l, double pmax) {
    lines[l].pmax = pmax;
    if (!(pmax < lines[l].susceptance * vv(lines[l])))
      lines[l].susceptance = pmax / (kUpratedPmaxShareOfCapacity * vv(lines[l]));
    uprated[l] = true;
  };
  for (std::size_t l = 0; l < lines.size(); ++l)
    if (!(lines[l].pmax < network.capacity(LineIndex{l}))) uprate(l, lines[l].pmax);
  const bool undeployable = keySetUndeployable(design);
  // The shown key set without its undeployable lines: removing key lines only lowers key degrees,
  // so the lines kept stay deployable (Definition 6.6).
  KeyLineSet key = design.key;
  if (undeployable)
    for (const KeyLinePlacement& p : placeKeyLines(network, design.key, options.placement))
      if (p.options.empty()) key.erase(p.line);
  const auto current = [&] { return Network(network.name(), network.buses(), lines, network.scenarios()); };
  std::vector<double> needed(lines.size(), 0.0);
  for (std::size_t pass = 0; undeployable; ++pass) {
    if (pass >= remedy_options.max_duty_iterations || remedy_options.progress.stopRequested()) return {};
    const FlowBounds bounds = boundLineFlows(current(), key, options.bounds());
    if (bounds.status != BoundsStatus::Ok) return {};
    bool raised = false;
    for (std::size_t l = 0; l < lines.size(); ++l) {
      if (bounds.lines[l].ok || key.contains(LineIndex{l})) continue;
      needed[l] = std::max(bounds.lines[l].ub, -bounds.lines[l].lb);
      if (!std::isfinite(needed[l])) return {};
      uprate(l, roundUp(needed[l], remedy_options.rating_step));
      raised = true;
    }
    if (!raised) break;
  }
  const Network result = current();
  if (!std::any_of(uprated.begin(), uprated.end(), [](bool u) { return u; })) return {};
  // A given key set is given without its undeployable lines (the why says so).
  DesignOptions verify = options;
  if (verify.key) verify.key = key;
  if (!designConfiguration(result, verify).valid) return {};
  std::vector<Remedy> out;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (!uprated[l]) continue;
    const Line& was = network.line(LineIndex{l});
    Remedy r;
    r.kind = RemedyKind::UprateLine;
    r.line = LineIndex{l};
    r.pmax = lines[l].pmax;
    if (lines[l].susceptance != was.susceptance) r.susceptance = lines[l].susceptance;
    r.why = "line " + was.id +
            (needed[l] > 0.0 ? ": its flow reaches " + number(needed[l]) + " over the range (pmax " + number(was.pmax) +
                                   ") with the " + std::to_string(key.size()) + " deployable key line(s) kept"
                             : ": pmax " + number(was.pmax) + " is not below its capacity " +
                                   number(network.capacity(LineIndex{l})) + " (Lemma 3.4)") +
            "; pmax " + number(r.pmax) + (r.susceptance ? ", B " + number(*r.susceptance) + " so that pmax < B*V*V" : "") +
            (options.key && key != *options.key ? " (key lines without the undeployable ones)" : "");
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace cedplan
