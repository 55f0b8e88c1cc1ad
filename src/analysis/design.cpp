#include "cedplan/analysis/design.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cedplan/analysis/exact_tension.hpp"

namespace cedplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Under Auto, the placement that keeps the guarantees without headroom on the droop inverters:
// without an infinite bus, asymmetric enforcement moves the centre-of-mass frequency, so every
// droop inverter leaves P_Ref (Lemma 6.4) and may leave the range Theorem 5.1's bounds assume;
// symmetric enforcement keeps it (Lemma 6.4, Thm 6.2). With an infinite bus the frequency is
// pinned at 0, and one CED inverter per line suffices.
Placement preferredPlacement(const Network& network, const std::vector<DeployOption>& candidates) {
  const bool symmetric_possible = std::any_of(candidates.begin(), candidates.end(),
                                              [](const DeployOption& o) { return o.placement == Placement::Symmetric; });
  return symmetric_possible && !network.infiniteBus() ? Placement::Symmetric : Placement::Asymmetric;
}

// Lemma 6.1 tension bounds of a key set: eqs. (144)-(145) from the flow bounds, and with the lp
// and kvl methods also the exact LP over the joint feasible set (docs/lp-method.md); the tighter is used.
class KeyTension {
 public:
  KeyTension(const Network& network, const KeyLineSet& key, const FlowBounds& bounds, const BoundOptions& options)
      : network_(network), bounds_(bounds) {
    const bool relaxation = options.method == BoundMethod::Lp || options.method == BoundMethod::Kvl;
    if (relaxation && bounds.status == BoundsStatus::Ok) {
      FlowRelaxationOptions lp;
      lp.capacity_rows = options.capacity_rows;
      lp.angle_law = options.method == BoundMethod::Kvl;  // with the fixpoint's angle domains
      lp.angle_domains = bounds.angle_domains;
      exact_.emplace(network, key, lp);
    }
  }
  // After a stop request the exact LPs are skipped: eqs. (144)-(145) alone are valid, only looser.
  void fill(CedDesign& d, const Progress& stop) {
    d.tension_sum = tensionBounds(network_, bounds_, d.assignment.line, d.assignment.bus);
    d.tension = d.tension_sum;
    d.tension_exact.reset();
    if (exact_ && !stop.stopRequested()) {
      d.tension_exact = exact_->bounds(d.assignment.line, d.assignment.bus);
      d.tension = tighterTension(d.tension_sum, *d.tension_exact);
    }
  }

 private:
  const Network& network_;
  const FlowBounds& bounds_;
  std::optional<ExactTension> exact_;
};

// A line can only be a deployed key line if neither end is a network bus (Definition 6.6: the CED
// end is an inverter, the far end a droop inverter, an infinite bus or a second CED inverter).
// With a monotone test (tightened, lp), if keying all such lines is not satisficing then no
// deployable key set is: every deployable set is a subset of them.
std::optional<NoDeployableSetProof> noDeployableSetProof(FlowBoundEvaluator& evaluator) {
  const Network& network = evaluator.network();
  const BoundOptions& bounds = evaluator.options();
  if (bounds.method == BoundMethod::Faithful) return std::nullopt;  // not monotone
  KeyLineSet capable(network.numLines());
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& line = network.line(LineIndex{l});
    if (network.bus(line.from).kind != BusKind::Network && network.bus(line.to).kind != BusKind::Network)
      capable.insert(LineIndex{l});
  }
  if (evaluator.isSatisficing(capable)) return std::nullopt;
  return NoDeployableSetProof{capable.size(), bounds.method};
}

}  // namespace

KeySetDeployment deployPlaced(FlowBoundEvaluator& evaluator, const KeyLineSet& key,
                              std::vector<KeyLinePlacement> placements, const DesignOptions& options) {
  KeySetDeployment deployment;
  deployment.key = key;
  deployment.bounds = evaluator.bounds(key);
  deployment.placements = std::move(placements);
  deployment.ced = sizeGains(evaluator.network(), key, deployment.bounds, deployment.placements, options);
  return deployment;
}

std::optional<KeySetDeployment> chooseKeySet(FlowBoundEvaluator& evaluator, const SearchResult& search,
                                             const DesignOptions& options) {
  const Network& network = evaluator.network();
  std::optional<KeySetDeployment> best;
  double best_gamma = kInf;
  for (const KeyLineSet& set : search.candidates()) {
    if (best && set.size() > best->key.size()) break;
    std::vector<KeyLinePlacement> placements = placeKeyLines(network, set, options.placement);
    if (!std::all_of(placements.begin(), placements.end(), [](const KeyLinePlacement& p) { return !p.options.empty(); }))
      continue;
    KeySetDeployment candidate = deployPlaced(evaluator, set, std::move(placements), options);
    if (candidate.bounds.status == BoundsStatus::Stopped) {  // no time left to compare: keep what is proven
      if (!best) best = std::move(candidate);
      break;
    }
    const double gamma = candidate.worstRequiredGamma();
    if (!best || gamma < best_gamma) {
      best = std::move(candidate);
      best_gamma = gamma;
    }
  }
  return best;
}

bool KeySetDeployment::deployable() const {
  return std::all_of(placements.begin(), placements.end(), [](const KeyLinePlacement& p) { return !p.options.empty(); });
}

double KeySetDeployment::worstRequiredGamma() const {
  if (bounds.status != BoundsStatus::Ok || !deployable()) return kInf;
  double worst = 1.0;
  for (const CedDesign& d : ced) worst = std::max(worst, d.gamma_max_required);
  return worst;
}

const DesignCheck* Design::firstFailedCheck() const {
  for (const DesignCheck& c : checks)
    if (!c.pass) return &c;
  return nullptr;
}

// Definitions 6.2, 6.6
std::vector<KeyLinePlacement> placeKeyLines(const Network& network, const KeyLineSet& key, PlacementPolicy policy) {
  std::vector<KeyLinePlacement> placements;
  for (const LineIndex l : key.lines()) {
    KeyLinePlacement p{l, deployOptions(network, key, l, policy), {}};
    if (policy == PlacementPolicy::Auto && !p.options.empty()) {
      const Placement preferred = preferredPlacement(network, p.options);
      std::erase_if(p.options, [&](const DeployOption& o) { return o.placement != preferred; });
    }
    if (p.options.empty()) p.why_not = whyNotDeployable(network, key, l, policy);
    placements.push_back(std::move(p));
  }
  return placements;
}

// Lemma 6.1, eqs. (144)-(145) and (157): gamma_max per CED inverter
std::vector<CedDesign> sizeGains(const Network& network, const KeyLineSet& key, const FlowBounds& bounds,
                                 const std::vector<KeyLinePlacement>& placements, const DesignOptions& options) {
  std::vector<CedDesign> ced;
  if (bounds.status != BoundsStatus::Ok) return ced;
  KeyTension tension(network, key, bounds, options.bounds());
  for (const KeyLinePlacement& p : placements) {
    std::optional<CedDesign> best;
    for (const DeployOption& option : p.options) {
      CedDesign d;
      d.assignment = assignmentsFor(network, p.line, option).front();
      tension.fill(d, options.search.progress);
      d.gamma_max_required = requiredGammaMax(network, p.line, option.ced_end, option.placement, d.tension);
      d.epsilon = options.epsilon;
      d.gamma_max = d.gamma_max_required * options.gamma_margin;
      if (!best || d.gamma_max_required < best->gamma_max_required) best = d;
    }
    if (!best) continue;
    ced.push_back(*best);
    if (best->assignment.placement == Placement::Symmetric) {
      CedDesign mirror = *best;
      mirror.assignment = assignmentsFor(network, p.line, {best->assignment.bus, Placement::Symmetric}).back();
      tension.fill(mirror, options.search.progress);
      ced.push_back(mirror);
    }
  }
  return ced;
}

KeySetDeployment deployKeySet(FlowBoundEvaluator& evaluator, const KeyLineSet& key, const DesignOptions& options) {
  return deployPlaced(evaluator, key, placeKeyLines(evaluator.network(), key, options.placement), options);
}

DesignOptions withWholeTimeLimit(const DesignOptions& options) {
  DesignOptions out = options;
  if (!options.search.time_limit) return out;
  out.search.progress = options.search.progress.withTimeLimit(*options.search.time_limit);
  out.search.time_limit = kSearchShareOfTimeLimit * *options.search.time_limit;
  return out;
}

// Theorem 5.1 and Procedure 5.2 (or the scalable searches) for the key set
KeySelection selectKeySet(const Network& network, const DesignOptions& options) {
  KeySelection selection;
  FlowBoundEvaluator evaluator(network, options.bounds(), options.search.progress);
  if (options.key) {
    selection.deployment = deployKeySet(evaluator, *options.key, options);
    return selection;
  }
  const SearchOptions& search = options.search;
  selection.no_deployable_proof = search.deployable ? noDeployableSetProof(evaluator) : std::nullopt;
  // Proven without a search: reported like a completed search that found nothing.
  selection.search = selection.no_deployable_proof ? SearchResult{} : searchKeyLineSets(network, search);
  if (selection.no_deployable_proof) selection.search->detail.emplace<MinimalSearch>().size.proven = true;
  if (auto chosen = chooseKeySet(evaluator, *selection.search, options)) {
    selection.outcome = KeySelectionOutcome::Chosen;
    selection.deployment = std::move(*chosen);
    return selection;
  }
  // Without a deployable set, show the smallest satisficing one and why it cannot be deployed.
  if (search.deployable) {
    SearchOptions any = search;
    any.deployable = false;
    selection.shown_search = searchKeyLineSets(network, any);
  }
  const SearchResult& shown = selection.shown_search ? *selection.shown_search : *selection.search;
  std::vector<KeyLineSet> found = shown.minimal();
  for (KeyLineSet& set : shown.satisficing()) found.push_back(std::move(set));
  if (found.empty()) {
    selection.outcome = KeySelectionOutcome::NoneSatisficing;
    selection.deployment = deployKeySet(evaluator, KeyLineSet(network.numLines()), options);
    return selection;
  }
  // It passes Theorem 5.1 but cannot be deployed.
  selection.outcome = KeySelectionOutcome::NoneDeployable;
  const KeyLineSet smallest = *std::min_element(
      found.begin(), found.end(), [](const KeyLineSet& a, const KeyLineSet& b) { return a.size() < b.size(); });
  selection.deployment = deployKeySet(evaluator, smallest, options);
  return selection;
}

// Theorem 5.1, Definitions 6.6 and 6.7, Lemma 3.4, each checked on the finished design
std::vector<DesignCheck> checkDesign(const Network& network, const Design& design,
                                     const std::vector<KeyLinePlacement>& placements) {
  std::vector<DesignCheck> checks;
  std::vector<LineIndex> undeployable;
  std::string why_not;
  for (const KeyLinePlacement& p : placements)
    if (p.options.empty()) {
      undeployable.push_back(p.line);
      if (why_not.empty()) why_not = p.why_not;
    }
  // Theorem 5.1
  DesignCheck theorem{DesignCheckId::Theorem51, design.bounds.satisficing, {}, {}, GainProblem::None, 0, 0.0};
  if (design.bounds.status == BoundsStatus::UnboundedCycle) {
    theorem.pass = false;
    theorem.lines = design.bounds.cycle;
  } else {
    for (std::size_t l = 0; l < design.bounds.lines.size(); ++l)
      if (!design.bounds.lines[l].ok) theorem.lines.push_back(LineIndex{l});
  }
  checks.push_back(theorem);
  // Definition 6.6, checked independently of how the assignment was built.
  std::vector<CedAssignment> sigma;
  for (const CedDesign& d : design.ced) sigma.push_back(d.assignment);
  const std::vector<std::string> violations = placementViolations(network, design.key, sigma);
  const bool placed = violations.empty() && undeployable.empty();
  checks.push_back({DesignCheckId::Definition66, placed, {}, placed ? "" : (undeployable.empty() ? violations.front() : why_not),
                    GainProblem::None, 0, 0.0});
  // Definition 6.7: the required bound recomputed from the tension bounds used, which must be no
  // looser than eqs. (144)-(145). The last problem found is reported.
  DesignCheck gain{DesignCheckId::Definition67, false, {}, {}, GainProblem::None, 0, 0.0};
  for (std::size_t i = 0; i < design.ced.size(); ++i) {
    const CedDesign& d = design.ced[i];
    const double required =
        requiredGammaMax(network, d.assignment.line, d.assignment.bus, d.assignment.placement, d.tension);
    if (d.tension.tau_max > d.tension_sum.tau_max + 1e-9 || d.tension.tau_min < d.tension_sum.tau_min - 1e-9) {
      gain.gain_problem = GainProblem::LooserThanEq144;
      gain.ced = i;
    }
    if (!std::isfinite(required)) {
      gain.gain_problem = GainProblem::InfiniteTension;
      gain.ced = i;
    } else if (!std::isfinite(d.gamma_max)) {  // a gain no inverter can apply, nor simulate accept
      gain.gain_problem = GainProblem::Overflow;
      gain.ced = i;
      gain.required_gamma = required;
    } else if (!(d.gamma_max >= required)) {
      gain.gain_problem = GainProblem::BelowRequired;
      gain.ced = i;
      gain.required_gamma = required;
    }
  }
  gain.pass = gain.gain_problem == GainProblem::None && design.bounds.status == BoundsStatus::Ok && undeployable.empty();
  if (!gain.pass && gain.gain_problem == GainProblem::None) gain.gain_problem = GainProblem::NoEnforcingInverter;
  checks.push_back(gain);
  // Lemma 3.4: the safe region lies in the principal region.
  DesignCheck capacity{DesignCheckId::PmaxBelowCapacity, true, {}, {}, GainProblem::None, 0, 0.0};
  for (std::size_t l = 0; l < network.numLines(); ++l)
    if (!(network.line(LineIndex{l}).pmax > 0.0 && network.line(LineIndex{l}).pmax < network.capacity(LineIndex{l})))
      capacity.lines.push_back(LineIndex{l});
  capacity.pass = capacity.lines.empty();
  checks.push_back(capacity);
  checks.push_back({DesignCheckId::KeyLinesDeployable, undeployable.empty(), undeployable, why_not, GainProblem::None, 0, 0.0});
  return checks;
}

// Theorem 5.1 with Definitions 6.6, 6.7 and Lemma 6.1
Design designConfiguration(const Network& network, const DesignOptions& given) {
  const DesignOptions options = withWholeTimeLimit(given);
  return assembleDesign(network, options, selectKeySet(network, options));
}

Design assembleDesign(const Network& network, const DesignOptions& options, KeySelection selection) {
  Design design;
  design.key = selection.deployment.key;
  design.key_source = options.key ? KeySource::Given : KeySource::Search;
  design.selection = selection.outcome;
  design.bounds = std::move(selection.deployment.bounds);
  design.ced = std::move(selection.deployment.ced);
  design.gamma_margin = options.gamma_margin;
  design.search = std::move(selection.search);
  design.no_deployable_proof = selection.no_deployable_proof;
  std::vector<bool> is_ced(network.numBuses(), false);
  for (const CedDesign& d : design.ced) is_ced[d.assignment.bus.value()] = true;
  for (std::size_t b = 0; b < network.numBuses(); ++b)
    if (network.bus(BusIndex{b}).kind == BusKind::Inverter && !is_ced[b]) design.droop_buses.push_back(BusIndex{b});
  design.checks = checkDesign(network, design, selection.deployment.placements);
  const bool key_found =
      design.selection == KeySelectionOutcome::Given || design.selection == KeySelectionOutcome::Chosen;
  design.valid = key_found && design.firstFailedCheck() == nullptr;
  return design;
}

ControlConfiguration controlFromDesign(const Design& design) {
  ControlConfiguration control;
  control.ced.reserve(design.ced.size());
  for (const CedDesign& ced : design.ced)
    control.ced.push_back({ced.assignment.bus, ced.assignment.line, ced.gamma_max, ced.epsilon});
  return control;
}

}  // namespace cedplan
