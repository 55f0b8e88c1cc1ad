#include "cedplan/analysis/rated_design.hpp"

#include <algorithm>
#include <set>
#include <utility>

namespace cedplan {

namespace {

using Signature = std::vector<std::size_t>;

// Key lines, then (bus, line) of every CED inverter: two alternatives with the same signature
// deploy the same configuration up to epsilon.
Signature signatureOf(const Design& design) {
  Signature s;
  for (const LineIndex l : design.key.lines()) s.push_back(l.value());
  s.push_back(static_cast<std::size_t>(-1));
  for (const CedDesign& c : design.ced) {
    s.push_back(c.assignment.bus.value());
    s.push_back(c.assignment.line.value());
  }
  return s;
}

// a before b by the rule of rated_design.hpp; equals keep the first found.
bool better(const RatingAssessment& a, const RatingAssessment& b) {
  const bool a_bounded = a.status != RatingStatus::NotBounded, b_bounded = b.status != RatingStatus::NotBounded;
  if (a_bounded != b_bounded) return a_bounded;
  const bool a_within = a.status == RatingStatus::WithinRating, b_within = b.status == RatingStatus::WithinRating;
  if (a_within != b_within) return a_within;
  // A droop inverter outside its range voids every guarantee (run: invalid); a CED inverter that
  // needs more is a rating to buy (run: needs_larger_ced_rating). The latter first.
  const bool a_droop = a.status == RatingStatus::DroopOutOfRange, b_droop = b.status == RatingStatus::DroopOutOfRange;
  if (a_droop != b_droop) return !a_droop;
  if (!a_within) {
    if (a.rating_excess < b.rating_excess - kDutyBoundSlack) return true;
    if (b.rating_excess < a.rating_excess - kDutyBoundSlack) return false;
  }
  return a.ced_duty < b.ced_duty - kDutyBoundSlack;
}

// Option indices per key line: every combination while there are at most `cap`; else option 0
// (the preferred) everywhere and every single-line change from it.
std::vector<std::vector<std::size_t>> placementCombinations(const std::vector<std::size_t>& counts, std::size_t cap) {
  std::size_t product = 1;
  for (const std::size_t c : counts) product = c == 0 ? 0 : (product > cap ? product : product * c);
  std::vector<std::vector<std::size_t>> out;
  if (product == 0) return out;
  std::vector<std::size_t> combo(counts.size(), 0);
  if (product <= cap) {
    for (;;) {
      out.push_back(combo);
      std::size_t i = 0;
      for (; i < combo.size(); ++i) {
        if (++combo[i] < counts[i]) break;
        combo[i] = 0;
      }
      if (i == combo.size()) return out;
    }
  }
  out.push_back(combo);
  for (std::size_t i = 0; i < counts.size(); ++i)
    for (std::size_t j = 1; j < counts[i]; ++j) {
      std::vector<std::size_t> changed = combo;
      changed[i] = j;
      out.push_back(std::move(changed));
    }
  return out;
}

// The deploy options of a key line an enumeration under `policy` may take, the preferred first:
// Auto means every option (the mixed enumeration), led by designConfiguration's preference.
std::vector<DeployOption> lineOptions(const Network& network, const KeyLineSet& key, LineIndex line,
                                      PlacementPolicy policy) {
  std::vector<DeployOption> options = deployOptions(network, key, line, policy);
  if (policy == PlacementPolicy::Auto) {
    const std::vector<KeyLinePlacement> preferred = placeKeyLines(network, key, PlacementPolicy::Auto);
    for (const KeyLinePlacement& p : preferred)
      if (p.line == line && !p.options.empty()) {
        const Placement first = p.options.front().placement;
        std::stable_partition(options.begin(), options.end(),
                              [&](const DeployOption& o) { return o.placement == first; });
      }
  }
  return options;
}

struct Candidate {
  Design design;
  ControlConfiguration control;
  DutyBounds duties;
  RatingAssessment rating;
  std::size_t alternative = 0;
};

class Chooser {
 public:
  Chooser(const Network& network, const DesignOptions& options, const RatedDesignOptions& rated, RatedDesign& out)
      : network_(network), options_(options), rated_(rated), out_(out),
        evaluator_(network, options.bounds(), options.search.progress) {}

  [[nodiscard]] bool stopped() const { return options_.search.progress.stopRequested(); }

  // Every valid alternative of the key sets under `policy`, each at its SPEC §9 epsilon.
  void enumerate(PlacementPolicy policy, const Design& base) {
    std::size_t visited = 0;
    for (const KeyLineSet& key : keySets(policy, base)) {
      if (stopped()) return;
      const FlowBounds bounds = evaluator_.bounds(key);
      if (bounds.status != BoundsStatus::Ok || !bounds.satisficing) continue;
      std::vector<std::vector<DeployOption>> per_line;
      std::vector<std::size_t> counts;
      for (const LineIndex l : key.lines()) {
        per_line.push_back(lineOptions(network_, key, l, policy));
        counts.push_back(per_line.back().size());
      }
      for (const std::vector<std::size_t>& combo : placementCombinations(counts, rated_.max_placements)) {
        if (stopped() || visited >= rated_.max_designs) return;
        ++visited;
        KeySelection selection;
        selection.outcome = options_.key ? KeySelectionOutcome::Given : KeySelectionOutcome::Chosen;
        selection.deployment.key = key;
        selection.deployment.bounds = bounds;
        const std::vector<LineIndex> lines = key.lines();
        for (std::size_t i = 0; i < lines.size(); ++i)
          selection.deployment.placements.push_back({lines[i], {per_line[i][combo[i]]}, {}});
        selection.deployment.ced =
            sizeGains(network_, key, bounds, selection.deployment.placements, options_);
        Design design = assembleDesign(network_, options_, std::move(selection));
        if (design.valid) tryDesign(std::move(design));
      }
    }
  }

  // SPEC §9 over the epsilon candidates: the largest within rating, else the least excess. A
  // narrower ramp lets the key line carry more before its CED inverter steps in, so the duties
  // shrink as epsilon does: the largest candidate is bounded first, then the smallest; when even
  // that leaves the rating it is the least excess, else the largest within rating is found by
  // bisection. Every candidate kept was bounded, so the choice is only as good as that order
  // makes it, never unsafe.
  void tryDesign(Design design) {
    if (!seen_.insert(signatureOf(design)).second) return;
    const std::vector<double> epsilons = rated_.fixed_epsilon || design.ced.empty()
                                             ? std::vector<double>{options_.epsilon}
                                             : rated_.epsilons;
    std::vector<std::optional<Candidate>> at(epsilons.size());
    const auto bound = [&](std::size_t i) -> const std::optional<Candidate>& {
      if (!at[i] && !stopped()) at[i] = boundAt(design, epsilons[i]);
      return at[i];
    };
    const auto within = [&](std::size_t i) {
      return bound(i) && bound(i)->rating.status == RatingStatus::WithinRating;
    };
    std::optional<std::size_t> pick;
    const std::size_t last = epsilons.size() - 1;
    if (within(0)) {
      pick = 0;
    } else if (last == 0 || !within(last)) {
      if (bound(last)) pick = last;
      if (bound(0) && (!pick || better(at[0]->rating, at[*pick]->rating))) pick = 0;
    } else {
      std::size_t lo = 0, hi = last;  // not within at lo, within at hi
      while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        (within(mid) ? hi : lo) = mid;
        if (stopped()) break;
      }
      pick = hi;
    }
    if (pick && at[*pick] && (!best_ || better(at[*pick]->rating, best_->rating))) best_ = std::move(at[*pick]);
  }

  // The configuration of `design` with every ramp at `epsilon`, bounded and recorded; none when stopped.
  std::optional<Candidate> boundAt(const Design& design, double epsilon) {
    Candidate c;
    c.design = design;
    for (CedDesign& d : c.design.ced) d.epsilon = epsilon;
    c.control = controlFromDesign(c.design);
    DutyBoundOptions duty = rated_.duty;
    duty.max_nodes = std::min(duty.max_nodes, rated_.comparison_nodes);
    duty.max_nodes_meshed = std::min(duty.max_nodes_meshed, rated_.comparison_nodes_meshed);
    duty.stop = options_.search.progress;
    c.duties = boundInverterDuties(network_, c.control, duty);
    if (c.duties.status == DutyBoundsStatus::Stopped) return std::nullopt;  // not compared: nothing was proven
    c.rating = assessRating(network_, c.duties);
    DesignAlternative alternative{c.design.key, {}, epsilon, c.rating};
    for (const CedDesign& d : c.design.ced) alternative.ced.push_back(d.assignment);
    out_.alternatives.push_back(std::move(alternative));
    c.alternative = out_.alternatives.size() - 1;
    options_.search.progress.advance(ProgressStage::Rating, out_.alternatives.size(), 0);  // total not known
    return c;
  }

  std::optional<Candidate>& best() { return best_; }

 private:
  // The key set designConfiguration would choose under `policy` first, then the other deployable
  // candidates of the search no more than one line larger than the smallest, in search order.
  std::vector<KeyLineSet> keySets(PlacementPolicy policy, const Design& base) {
    if (options_.key || !base.search) return {base.key};
    DesignOptions under = options_;
    under.placement = policy;
    std::vector<KeyLineSet> out;
    if (std::optional<KeySetDeployment> first = chooseKeySet(evaluator_, *base.search, under)) out.push_back(first->key);
    std::optional<std::size_t> smallest;
    for (const KeyLineSet& set : base.search->candidates()) {
      if (out.size() >= rated_.max_key_sets) break;
      if (smallest && set.size() > *smallest + 1) break;
      const std::vector<KeyLinePlacement> placements = placeKeyLines(network_, set, policy);
      if (!std::all_of(placements.begin(), placements.end(),
                       [](const KeyLinePlacement& p) { return !p.options.empty(); }))
        continue;
      if (!smallest) smallest = set.size();
      if (std::find(out.begin(), out.end(), set) == out.end()) out.push_back(set);
    }
    // Near-minimal: the first set with one more line, when the search reported none.
    for (std::size_t l = 0; !out.empty() && out.size() < rated_.max_key_sets && l < network_.numLines(); ++l) {
      KeyLineSet larger = out.front();
      if (larger.contains(LineIndex{l})) continue;
      larger.insert(LineIndex{l});
      const std::vector<KeyLinePlacement> placements = placeKeyLines(network_, larger, policy);
      if (std::all_of(placements.begin(), placements.end(), [](const KeyLinePlacement& p) { return !p.options.empty(); }) &&
          std::find(out.begin(), out.end(), larger) == out.end())
        out.push_back(std::move(larger));
    }
    return out;
  }

  const Network& network_;
  const DesignOptions& options_;
  const RatedDesignOptions& rated_;
  RatedDesign& out_;
  FlowBoundEvaluator evaluator_;
  std::set<Signature> seen_;
  std::optional<Candidate> best_;
};

}  // namespace

RatingAssessment assessRating(const Network& network, const DutyBounds& duties) {
  RatingAssessment a;
  if (duties.status != DutyBoundsStatus::Ok) return a;
  bool ced_out = false, droop_out = false;
  for (const InverterDuty& d : duties.inverters) {
    const Bus& bus = network.bus(d.bus);
    const double excess = d.supplyExcess(bus) + d.sinkExcess(bus);
    a.rating_excess += excess;
    if (d.ced_line) a.ced_duty += std::max(0.0, d.supply.bound) + std::max(0.0, -d.sink.bound);
    if (excess > kDutyBoundSlack) (d.ced_line ? ced_out : droop_out) = true;
  }
  a.status = droop_out ? RatingStatus::DroopOutOfRange
             : ced_out ? RatingStatus::NeedsLargerCedRating
                       : RatingStatus::WithinRating;
  return a;
}

// Issue 11 item 6 over Definitions 6.6, 6.7 and SPEC §9 'Rating'
RatedDesign designByWorstCase(const Network& network, const DesignOptions& given, const RatedDesignOptions& rated) {
  const DesignOptions options = withWholeTimeLimit(given);
  RatedDesign out;
  Design base = assembleDesign(network, options, selectKeySet(network, options));
  if (!base.valid) {
    out.design = std::move(base);
    out.control = controlFromDesign(out.design);
    return out;
  }
  Chooser chooser(network, options, rated, out);
  chooser.tryDesign(base);  // designConfiguration's own choice: the first (ties keep it)
  if (!base.ced.empty()) {
    // Auto: the mixed enumeration (led by the preferred placement), then each pure policy.
    std::vector<PlacementPolicy> policies{options.placement};
    if (options.placement == PlacementPolicy::Auto)
      policies.insert(policies.end(), {PlacementPolicy::Symmetric, PlacementPolicy::Asymmetric});
    for (const PlacementPolicy policy : policies) chooser.enumerate(policy, base);
  }
  out.stopped = chooser.stopped();
  std::optional<Candidate>& best = chooser.best();
  if (!best) {  // stopped before any bound: the design as designConfiguration made it, not bounded
    out.design = std::move(base);
    out.control = controlFromDesign(out.design);
    out.duties.status = DutyBoundsStatus::Stopped;
    out.duties.message = "stopped before the worst-case duty bound";
    return out;
  }
  // The chosen configuration bounded again in full (the comparison's bounds were capped).
  DutyBoundOptions full = rated.duty;
  full.stop = options.search.progress;
  DutyBounds duties = boundInverterDuties(network, best->control, full);
  if (duties.status == DutyBoundsStatus::Ok) {
    best->duties = std::move(duties);
    best->rating = assessRating(network, best->duties);
  }
  out.design = std::move(best->design);
  out.design.key_source = base.key_source;
  out.design.selection = base.selection;
  out.design.search = std::move(base.search);
  out.design.no_deployable_proof = base.no_deployable_proof;
  out.control = std::move(best->control);
  out.duties = std::move(best->duties);
  out.rating = best->rating;
  out.chosen = best->alternative;
  return out;
}

}  // namespace cedplan
