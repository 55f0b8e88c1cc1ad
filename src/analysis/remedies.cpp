// Remedies for ratings, ranges and placements (include/cedplan/analysis/remedies.hpp); the
// deployability remedies (add_ced_inverter, uprate_line) are in remedies_deployability.cpp.
#include "cedplan/analysis/remedies.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "remedy_support.hpp"

namespace cedplan {

namespace remedy_detail {

std::string number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", x + 0.0);
  return text;
}

double typicalDroopGain(const Network& network) {
  std::vector<double> gains;
  for (const Bus& bus : network.buses())
    if (bus.kind == BusKind::Inverter) gains.push_back(bus.droop_gain);
  if (gains.empty()) return kDefaultDroopGain;
  std::sort(gains.begin(), gains.end());
  return gains[gains.size() / 2];
}

Network withBusChanges(const Network& network, const std::vector<BusChange>& changes) {
  std::vector<Bus> buses = network.buses();
  for (const BusChange& c : changes) {
    Bus& bus = buses[c.bus.value()];
    if (bus.kind == BusKind::Network) {
      bus.kind = BusKind::Inverter;
      bus.droop_gain = c.droop_gain;
    }
    bus.pg_min = c.pg_min;
    bus.pg_max = c.pg_max;
  }
  return Network(network.name(), std::move(buses), network.lines(), network.scenarios());
}

bool keySetUndeployable(const Design& design) {
  if (design.selection == KeySelectionOutcome::NoneDeployable || design.selection == KeySelectionOutcome::NoneSatisficing)
    return true;
  return std::any_of(design.checks.begin(), design.checks.end(),
                     [](const DesignCheck& c) { return c.id == DesignCheckId::KeyLinesDeployable && !c.pass; });
}

double totalExcess(const Network& network, const DutyBounds& duties, const DutyBoundOptions& options) {
  double total = 0.0;
  for (const InverterDuty& d : duties.inverters) {
    const Bus& bus = network.bus(d.bus);
    const double over = d.supply.bound - bus.pg_max;
    const double under = bus.pg_min - d.sink.bound;
    if (!withinDutyTolerance(over, bus.pg_max, options)) total += over;
    if (!withinDutyTolerance(under, bus.pg_min, options)) total += under;
  }
  return total;
}

}  // namespace remedy_detail

using namespace remedy_detail;

namespace {

std::string busName(const Network& network, BusIndex bus) { return "bus " + network.bus(bus).id; }

std::string range(double lo, double hi) {
  std::string text = "[";
  text += number(lo);
  text += ", ";
  text += number(hi);
  text += "]";
  return text;
}

// The one narrowing of a bus quantity towards `extreme` by the share t of its range.
struct Narrowing {
  BusIndex bus;
  RangeQuantity quantity = RangeQuantity::PlMax;
  double current = 0.0;
  double extreme = 0.0;
  [[nodiscard]] double limitAt(double t) const { return current + t * (extreme - current); }
};

Network narrowed(const Network& network, const Narrowing& n, double limit) {
  Remedy r;
  r.kind = RemedyKind::NarrowRange;
  r.bus = n.bus;
  r.quantity = n.quantity;
  r.limit = limit;
  return applyRemedies(network, {r});
}

// Every quantity of the box that can be narrowed: pl_max towards 0, pg_max towards pg_min and
// pg_min towards pg_max (inverters; a network bus's constant source is not a range).
std::vector<Narrowing> narrowings(const Network& network) {
  std::vector<Narrowing> out;
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    if (bus.pl_max > 0.0) out.push_back({BusIndex{b}, RangeQuantity::PlMax, bus.pl_max, 0.0});
    if (bus.kind == BusKind::Inverter && bus.pg_max > bus.pg_min) {
      out.push_back({BusIndex{b}, RangeQuantity::PgMax, bus.pg_max, bus.pg_min});
      out.push_back({BusIndex{b}, RangeQuantity::PgMin, bus.pg_min, bus.pg_max});
    }
  }
  return out;
}

// A limit rounded to the rating step in the narrowing direction (never past the extreme).
double roundedLimit(const Narrowing& n, double limit, double step) {
  const double r = n.extreme < n.current ? roundDown(limit, step) : roundUp(limit, step);
  return n.extreme < n.current ? std::max(r, n.extreme) : std::min(r, n.extreme);
}

}  // namespace

bool withinDutyTolerance(double excess, double limit, const DutyBoundOptions& options) {
  return excess <= std::max(kDutyBoundSlack, options.tolerance * (1.0 + std::abs(limit)));
}

Network applyRemedies(const Network& network, const std::vector<Remedy>& remedies) {
  std::vector<Bus> buses = network.buses();
  std::vector<Line> lines = network.lines();
  for (const Remedy& r : remedies) {
    switch (r.kind) {
      case RemedyKind::RateCedInverter:
      case RemedyKind::RateDroopInverter:
        buses[r.bus->value()].pg_min = r.pg_min;
        buses[r.bus->value()].pg_max = r.pg_max;
        break;
      case RemedyKind::AddCedInverter: {
        Bus& bus = buses[r.bus->value()];
        bus.kind = BusKind::Inverter;
        bus.droop_gain = r.droop_gain;
        bus.pg_min = r.pg_min;
        bus.pg_max = r.pg_max;
        break;
      }
      case RemedyKind::UprateLine:
        lines[r.line->value()].pmax = r.pmax;
        if (r.susceptance) lines[r.line->value()].susceptance = *r.susceptance;
        break;
      case RemedyKind::NarrowRange: {
        Bus& bus = buses[r.bus->value()];
        if (r.quantity == RangeQuantity::PlMax) bus.pl_max = std::min(bus.pl_max, r.limit);
        if (r.quantity == RangeQuantity::PgMax) bus.pg_max = std::max(bus.pg_min, std::min(bus.pg_max, r.limit));
        if (r.quantity == RangeQuantity::PgMin) bus.pg_min = std::min(bus.pg_max, std::max(bus.pg_min, r.limit));
        break;
      }
      case RemedyKind::ChangePlacement:
        break;  // a design option, not file content
    }
  }
  return Network(network.name(), std::move(buses), std::move(lines), network.scenarios());
}

// Definition 5.1's box shrunk on one quantity: the duty bound (Lemma 6.2's assumption) as the oracle
std::optional<Remedy> narrowRangeRemedy(const Network& network, const ControlConfiguration& control, BusIndex bus,
                                        bool sink, const RemedyOptions& options) {
  DutyBoundOptions oracle_options = options.duty;
  oracle_options.buses = {bus};
  // The duty of `bus` within its rating on `candidate` (its own range may be the one narrowed).
  const auto fixes = [&](const Network& candidate) {
    const DutyBounds d = boundInverterDuties(candidate, control, oracle_options);
    const InverterDuty* duty = d.find(bus);
    if (d.status != DutyBoundsStatus::Ok || duty == nullptr) return false;
    const Bus& b = candidate.bus(bus);
    return sink ? withinDutyTolerance(b.pg_min - duty->sink.bound, b.pg_min, options.duty)
                : withinDutyTolerance(duty->supply.bound - b.pg_max, b.pg_max, options.duty);
  };
  std::optional<Remedy> best;
  double best_share = 2.0;
  for (const Narrowing& n : narrowings(network)) {
    if (options.progress.stopRequested()) break;
    // A share of the quantity's range that fixes it; the duty bound is monotone in the box.
    std::optional<double> fixing;
    for (const double t : {1.0, 0.75, 0.5, 0.25})
      if (t < best_share && fixes(narrowed(network, n, n.limitAt(t)))) fixing = t;
      else if (fixing) break;
    if (!fixing) continue;
    double lo = 0.0, hi = *fixing;
    for (std::size_t i = 0; i < options.bisection_steps; ++i) {
      const double mid = 0.5 * (lo + hi);
      (fixes(narrowed(network, n, n.limitAt(mid))) ? hi : lo) = mid;
    }
    double limit = roundedLimit(n, n.limitAt(hi), options.rating_step);
    if (!fixes(narrowed(network, n, limit))) limit = n.limitAt(hi);
    const double share = std::abs(limit - n.current) / std::abs(n.extreme - n.current);
    if (best && share >= best_share) continue;
    Remedy r;
    r.kind = RemedyKind::NarrowRange;
    r.bus = n.bus;
    r.quantity = n.quantity;
    r.limit = limit;
    const Bus& at = network.bus(bus);
    r.why = busName(network, bus) + (sink ? " would have to sink below its pg_min " + number(at.pg_min)
                                          : " would have to supply above its pg_max " + number(at.pg_max)) +
            "; with " + toString(n.quantity) + " of " + busName(network, n.bus) + (n.quantity == RangeQuantity::PgMin ? " >= " : " <= ") +
            number(limit) + " (now " + number(n.current) + ") its duty bound stays within (bisection on the limit)";
    best = r;
    best_share = share;
  }
  return best;
}

// Lemma 6.2's assumption over the range: the rating each inverter needs, as a fixed point
std::vector<Remedy> ratingRemedies(const Network& network, const ControlConfiguration& control,
                                   const DutyBounds& duties, const RemedyOptions& options) {
  if (duties.status != DutyBoundsStatus::Ok) return {};
  Network current = network;
  DutyBounds bound = duties;
  std::vector<Remedy> narrowings_made;
  std::set<BusIndex> rated;
  for (std::size_t pass = 0;; ++pass) {
    std::vector<BusChange> changes;
    std::optional<Remedy> narrowing;
    for (const InverterDuty& d : bound.inverters) {
      const Bus& bus = current.bus(d.bus);
      double lo = bus.pg_min, hi = bus.pg_max;
      if (!withinDutyTolerance(d.supply.bound - bus.pg_max, bus.pg_max, options.duty))
        hi = roundUp(d.supply.bound, options.rating_step);
      if (!withinDutyTolerance(bus.pg_min - d.sink.bound, bus.pg_min, options.duty)) {
        // A device that cannot absorb (pg_min >= 0 in the file) is never asked to.
        const bool absorbs = network.bus(d.bus).pg_min < 0.0 || d.sink.bound >= 0.0;
        if (absorbs) {
          lo = roundDown(d.sink.bound, options.rating_step);
          if (network.bus(d.bus).pg_min >= 0.0) lo = std::max(lo, 0.0);
        } else if (!narrowing) {
          narrowing = narrowRangeRemedy(current, control, d.bus, true, options);
          if (!narrowing) return {};  // nothing within this model's remedies fixes it
        }
      }
      if (lo != bus.pg_min || hi != bus.pg_max) {
        changes.push_back({d.bus, lo, hi, bus.droop_gain});
        rated.insert(d.bus);
      }
    }
    if (changes.empty() && !narrowing) break;
    if (pass + 1 >= options.max_duty_iterations || options.progress.stopRequested()) return {};
    current = withBusChanges(current, changes);
    if (narrowing) {
      current = applyRemedies(current, {*narrowing});
      narrowings_made.push_back(*narrowing);
    }
    bound = boundInverterDuties(current, control, options.duty);
    if (bound.status != DutyBoundsStatus::Ok) return {};
  }
  std::vector<Remedy> out;
  for (const BusIndex bus : rated) {
    const InverterDuty* before = duties.find(bus);
    const InverterDuty* after = bound.find(bus);
    Remedy r;
    r.bus = bus;
    r.kind = before->ced_line ? RemedyKind::RateCedInverter : RemedyKind::RateDroopInverter;
    r.pg_min = current.bus(bus).pg_min;
    r.pg_max = current.bus(bus).pg_max;
    r.duty_min = before->sink.bound;
    r.duty_max = before->supply.bound;
    const Bus& was = network.bus(bus);
    r.why = busName(network, bus) + (before->ced_line ? " (CED on line " + network.line(*before->ced_line).id + ")" : " (droop)") +
            ": duty bound " + range(before->sink.bound, before->supply.bound) + " over the range, rating " +
            range(was.pg_min, was.pg_max) + "; rated " + range(r.pg_min, r.pg_max) + " its duty bound is " +
            range(after->sink.bound, after->supply.bound) + " (the wider set-point box moves the bound too)";
    out.push_back(std::move(r));
  }
  for (Remedy& r : narrowings_made) out.push_back(std::move(r));
  return out;
}

// Definition 6.6: the alternatives' duty bounds compared
std::vector<Remedy> placementRemedies(const Network& network, const DesignOptions& options, const Design& design,
                                      const RemedyOptions& remedy_options) {
  std::vector<Remedy> out;
  if (!design.valid) {
    // Another policy may deploy what this one cannot (e.g. symmetric needs two CED ends).
    for (const PlacementPolicy policy : {PlacementPolicy::Auto, PlacementPolicy::Asymmetric, PlacementPolicy::Symmetric}) {
      if (policy == options.placement || remedy_options.progress.stopRequested()) continue;
      DesignOptions other = options;
      other.placement = policy;
      const Design alt = designConfiguration(network, other);
      if (!alt.valid) continue;
      Remedy r;
      r.kind = RemedyKind::ChangePlacement;
      r.placement = policy;
      if (!alt.ced.empty()) {
        r.bus = alt.ced.front().assignment.bus;
        r.line = alt.ced.front().assignment.line;
      }
      r.why = std::string("the design with --placement ") + toString(policy) + " is valid (" + std::to_string(alt.ced.size()) +
              " CED inverters), the " + toString(options.placement) + " one is not";
      out.push_back(std::move(r));
      break;
    }
    return out;
  }
  const DutyBounds duties = boundInverterDuties(network, controlFromDesign(design), remedy_options.duty);
  if (duties.status != DutyBoundsStatus::Ok) return out;
  const double base = totalExcess(network, duties, remedy_options.duty);
  if (base <= 0.0) return out;
  // The design's own option per key line (its first CED entry), to vary one line at a time.
  std::vector<KeyLinePlacement> chosen;
  for (const LineIndex l : design.key.lines())
    for (const CedDesign& d : design.ced)
      if (d.assignment.line == l) {
        chosen.push_back({l, {DeployOption{d.assignment.bus, d.assignment.placement}}, {}});
        break;
      }
  if (chosen.size() != design.key.size()) return out;
  std::optional<Remedy> best;
  double best_excess = base;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    for (const DeployOption& option : deployOptions(network, design.key, chosen[i].line, PlacementPolicy::Auto)) {
      const DeployOption& now = chosen[i].options.front();
      if (option.placement == now.placement && (option.ced_end == now.ced_end || option.placement == Placement::Symmetric))
        continue;
      if (remedy_options.progress.stopRequested()) return out;
      std::vector<KeyLinePlacement> placements = chosen;
      placements[i].options = {option};
      Design alt = design;
      alt.ced = sizeGains(network, design.key, design.bounds, placements, options);
      alt.checks = checkDesign(network, alt, placements);
      if (alt.firstFailedCheck() != nullptr) continue;
      const DutyBounds d = boundInverterDuties(network, controlFromDesign(alt), remedy_options.duty);
      if (d.status != DutyBoundsStatus::Ok) continue;
      const double excess = totalExcess(network, d, remedy_options.duty);
      if (excess >= best_excess - remedy_options.duty.tolerance) continue;
      Remedy r;
      r.kind = RemedyKind::ChangePlacement;
      r.line = chosen[i].line;
      r.bus = option.ced_end;
      r.placement = option.placement == Placement::Symmetric ? PlacementPolicy::Symmetric : PlacementPolicy::Asymmetric;
      r.why = "line " + network.line(chosen[i].line).id + " enforced " + toString(option.placement) +
              (option.placement == Placement::Asymmetric ? " from " + busName(network, option.ced_end) : std::string{}) +
              ": total duty excess over the ratings " + number(excess) + " instead of " + number(base) +
              " (worst-case duty bounds of both)";
      best = r;
      best_excess = excess;
    }
  }
  if (best) out.push_back(std::move(*best));
  return out;
}

RemedySearch designRemedies(const Network& network, const DesignOptions& options, const Design& design,
                            const ControlConfiguration& control, const DutyBounds& duties,
                            const RemedyOptions& remedy_options) {
  RemedySearch out;
  std::size_t alternative = 0;
  const auto add = [&](std::vector<Remedy> remedies) {
    if (remedies.empty()) return;
    for (Remedy& r : remedies) {
      r.alternative = alternative;
      out.remedies.push_back(std::move(r));
    }
    ++alternative;
  };
  if (design.valid) {
    if (totalExcess(network, duties, remedy_options.duty) <= 0.0) return out;
    add(ratingRemedies(network, control, duties, remedy_options));
    for (Remedy& r : placementRemedies(network, options, design, remedy_options)) add({std::move(r)});
    if (out.remedies.empty()) out.note = "no rating, range or placement change found that keeps every duty within rating";
    return out;
  }
  for (Remedy& r : placementRemedies(network, options, design, remedy_options)) add({std::move(r)});
  if (keySetUndeployable(design)) {
    RemedySearch added = addInverterRemedies(network, options, remedy_options);
    out.complete = added.complete;
    out.bus_sets_tried = added.bus_sets_tried;
    out.designs = added.designs;
    out.note = added.note;
    add(std::move(added.remedies));
  }
  add(uprateRemedies(network, options, design, remedy_options));
  return out;
}

RemedySearch remediesFor(const Network& network, const DesignOptions& options, const RatedDesign& rated) {
  if (rated.design.valid && rated.rating.rating_excess <= 0.0) return {};
  RemedyOptions remedy_options;
  remedy_options.progress = options.search.progress;
  return designRemedies(network, options, rated.design, rated.control, rated.duties, remedy_options);
}

}  // namespace cedplan
