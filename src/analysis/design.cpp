#include "cedplan/analysis/design.hpp"

#include "cedplan/analysis/exact_tension.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cedplan {

namespace {

std::string joinLineIds(const Network& network, const std::vector<LineIndex>& lines) {
  std::string out;
  for (const LineIndex l : lines) out += (out.empty() ? "" : ", ") + network.line(l).id;
  return out;
}

std::string formatNumber(double x) {
  std::ostringstream s;
  s.precision(7);
  s << x;
  return s.str();
}

bool deployable(const Network& network, const KeyLineSet& key, PlacementPolicy policy) {
  for (const LineIndex l : key.lines())
    if (deployOptions(network, key, l, policy).empty()) return false;
  return true;
}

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
// method also the exact LP over the joint feasible set (docs/lp-method.md); the tighter is used.
class KeyTension {
 public:
  KeyTension(const Network& network, const KeyLineSet& key, const FlowBounds& bounds, const DesignOptions& options)
      : network_(network), bounds_(bounds) {
    if (options.method == BoundMethod::Lp && bounds.status == BoundsStatus::Ok) {
      FlowRelaxationOptions lp;
      lp.capacity_rows = options.capacity_rows;
      exact_.emplace(network, key, lp);
    }
  }
  void fill(CedDesign& d) {
    d.tension_sum = tensionBounds(network_, bounds_, d.assignment.line, d.assignment.bus);
    d.tension = d.tension_sum;
    if (exact_) {
      d.tension_exact = exact_->bounds(d.assignment.line, d.assignment.bus);
      d.tension = tighterTension(d.tension_sum, *d.tension_exact);
    }
  }

 private:
  const Network& network_;
  const FlowBounds& bounds_;
  std::optional<ExactTension> exact_;
};

BoundOptions boundOptions(const DesignOptions& options) { return BoundOptions{options.method, options.capacity_rows}; }

// A line can only be a deployed key line if neither end is a network bus (Definition 6.6: the CED
// end is an inverter, the far end a droop inverter, an infinite bus or a second CED inverter).
// With a monotone test (tightened, lp), if keying all such lines is not satisficing then no
// deployable key set is: every deployable set is a subset of them. Returns the proof, if any.
std::optional<std::string> noDeployableSetProof(const Network& network, const DesignOptions& options) {
  if (options.method == BoundMethod::Faithful) return std::nullopt;  // not monotone
  KeyLineSet capable(network.numLines());
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& line = network.line(LineIndex{l});
    if (network.bus(line.from).kind != BusKind::Network && network.bus(line.to).kind != BusKind::Network)
      capable.insert(LineIndex{l});
  }
  if (isConstraintSatisficing(network, capable, boundOptions(options))) return std::nullopt;
  return "no deployable key line set exists: even keying all " + std::to_string(capable.size()) +
         " lines without a network-bus end is not constraint-satisficing (" + toString(options.method) +
         " test, monotone)";
}

// The deployment of one key line needing the least gamma_max (under Auto, among the preferred
// placement's options).
std::optional<CedDesign> bestDeployment(const Network& network, const KeyLineSet& key, KeyTension& tension,
                                        LineIndex line, const DesignOptions& options) {
  std::vector<DeployOption> candidates = deployOptions(network, key, line, options.placement);
  if (options.placement == PlacementPolicy::Auto) {
    const Placement preferred = preferredPlacement(network, candidates);
    std::erase_if(candidates, [&](const DeployOption& o) { return o.placement != preferred; });
  }
  std::optional<CedDesign> best;
  for (const DeployOption& option : candidates) {
    CedDesign d;
    d.assignment = assignmentsFor(network, line, option).front();
    tension.fill(d);
    d.gamma_max_required = requiredGammaMax(network, line, option.ced_end, option.placement, d.tension);
    d.epsilon = options.epsilon;
    d.gamma_max = d.gamma_max_required * options.gamma_margin;
    if (!best || d.gamma_max_required < best->gamma_max_required) best = d;
  }
  return best;
}

// Largest required gamma over the key set's lines (infinity when a line cannot be deployed).
double worstRequiredGamma(const Network& network, const KeyLineSet& key, const DesignOptions& options) {
  const FlowBounds bounds = boundLineFlows(network, key, boundOptions(options));
  if (bounds.status != BoundsStatus::Ok) return std::numeric_limits<double>::infinity();
  KeyTension tension(network, key, bounds, options);
  double worst = 1.0;
  for (const LineIndex l : key.lines()) {
    const auto d = bestDeployment(network, key, tension, l, options);
    worst = std::max(worst, d ? d->gamma_max_required : std::numeric_limits<double>::infinity());
  }
  return worst;
}

// The smallest satisficing set that admits a Definition 6.6 placement; among equals the one
// needing the least gamma_max, then the first in search order.
std::optional<KeyLineSet> chooseKeySet(const Network& network, const SearchResult& search,
                                       const DesignOptions& options) {
  // Mode all lists every satisficing set; the scalable modes put their answer in minimal /
  // irreducible (deployable already when the search was asked to be).
  std::vector<KeyLineSet> candidates = search.minimal;
  candidates.insert(candidates.end(), search.irreducible.begin(), search.irreducible.end());
  candidates.insert(candidates.end(), search.satisficing.begin(), search.satisficing.end());
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const KeyLineSet& a, const KeyLineSet& b) { return a.size() < b.size(); });
  std::optional<KeyLineSet> best;
  double best_gamma = std::numeric_limits<double>::infinity();
  for (const KeyLineSet& set : candidates) {
    if (best && set.size() > best->size()) break;
    if (!deployable(network, set, options.placement)) continue;
    const double gamma = worstRequiredGamma(network, set, options);
    if (!best || gamma < best_gamma) {
      best = set;
      best_gamma = gamma;
    }
  }
  return best;
}

void addCheck(Design& design, std::string name, bool pass, std::string detail) {
  design.checks.push_back({std::move(name), pass, std::move(detail)});
}

void addChecks(const Network& network, const DesignOptions& options, Design& design,
               const std::vector<std::string>& undeployable) {
  // Theorem 5.1
  if (design.bounds.status == BoundsStatus::UnboundedCycle) {
    addCheck(design, "theorem_5_1", false,
             "Procedure 5.1 fails: the cycle " + joinLineIds(network, design.bounds.cycle) + " has no key line");
  } else {
    std::vector<LineIndex> failing;
    for (std::size_t l = 0; l < design.bounds.lines.size(); ++l)
      if (!design.bounds.lines[l].ok) failing.push_back(LineIndex{l});
    addCheck(design, "theorem_5_1", design.bounds.satisficing,
             failing.empty() ? "every line's Procedure 5.1 bounds lie within [-pmax, pmax]"
                             : "bounds exceed pmax on " + joinLineIds(network, failing));
  }
  // Definition 6.6, checked independently of how the assignment was built.
  std::vector<CedAssignment> sigma;
  for (const CedDesign& d : design.ced) sigma.push_back(d.assignment);
  const std::vector<std::string> violations = placementViolations(network, design.key, sigma);
  const bool placed = violations.empty() && undeployable.empty();
  addCheck(design, "definition_6_6", placed,
           placed ? std::to_string(sigma.size()) + " CED inverter(s), each enforcing one key line"
                  : (undeployable.empty() ? violations.front() : undeployable.front()));
  // Definition 6.7: recompute the required bound from the tension bounds used, which must be no
  // looser than eqs. (144)-(145).
  std::string gamma_problem;
  for (const CedDesign& d : design.ced) {
    const TensionBounds sum = tensionBounds(network, design.bounds, d.assignment.line, d.assignment.bus);
    const double required =
        requiredGammaMax(network, d.assignment.line, d.assignment.bus, d.assignment.placement, d.tension);
    if (d.tension.tau_max > sum.tau_max + 1e-9 || d.tension.tau_min < sum.tau_min - 1e-9)
      gamma_problem = "line " + network.line(d.assignment.line).id + ": tension bounds looser than eq. (144)";
    const std::string where = "line " + network.line(d.assignment.line).id + " (CED at bus " +
                              network.bus(d.assignment.bus).id + ")";
    if (!std::isfinite(required))
      gamma_problem = where + ": no finite gamma_max enforces it (tension bound is infinite)";
    else if (!(d.gamma_max >= required))
      gamma_problem = where + ": gamma_max " + formatNumber(d.gamma_max) + " < required " + formatNumber(required);
  }
  const bool gamma_ok = gamma_problem.empty() && design.bounds.status == BoundsStatus::Ok && undeployable.empty();
  addCheck(design, "definition_6_7", gamma_ok,
           gamma_ok ? "every gamma_max >= its eq. (157) bound (margin " + formatNumber(options.gamma_margin) + ")"
                    : (gamma_problem.empty() ? "not every key line has an enforcing CED inverter" : gamma_problem));
  // Lemma 3.4: the safe region lies in the principal region.
  std::vector<LineIndex> over;
  for (std::size_t l = 0; l < network.numLines(); ++l)
    if (!(network.line(LineIndex{l}).pmax > 0.0 && network.line(LineIndex{l}).pmax < network.capacity(LineIndex{l})))
      over.push_back(LineIndex{l});
  addCheck(design, "pmax_below_capacity", over.empty(),
           over.empty() ? "0 < pmax < B*V*V on every line" : "violated on " + joinLineIds(network, over));
  addCheck(design, "key_lines_deployable", undeployable.empty(),
           undeployable.empty() ? "every key line admits a Definition 6.6 placement" : undeployable.front());
}

}  // namespace

std::vector<std::string> designOptionProblems(const DesignOptions& options) {
  std::vector<std::string> problems;
  if (!(options.gamma_margin >= 1.0 && std::isfinite(options.gamma_margin)))
    problems.push_back("gamma margin = " + formatNumber(options.gamma_margin) + ": must be a finite number >= 1");
  if (!(options.epsilon > 0.0 && options.epsilon < 1.0))
    problems.push_back("epsilon = " + formatNumber(options.epsilon) + ": must satisfy 0 < epsilon < 1");
  return problems;
}

// Theorem 5.1 with Definitions 6.6, 6.7 and Lemma 6.1
Design designConfiguration(const Network& network, const DesignOptions& options) {
  Design design;
  if (options.key) {
    design.key = *options.key;
    design.key_source = "given";
  } else {
    SearchOptions search_options = options.search;
    search_options.method = options.method;
    search_options.capacity_rows = options.capacity_rows;
    const std::optional<std::string> hopeless =
        search_options.deployable ? noDeployableSetProof(network, options) : std::nullopt;
    if (hopeless) {
      // Proven without a search: report it like a completed search that found nothing.
      design.search = SearchResult{};
      design.search->proven = true;
      design.search->note = *hopeless;
    } else {
      design.search = searchKeyLineSets(network, search_options);
    }
    design.key_source = "search";
    const auto chosen = chooseKeySet(network, *design.search, options);
    // Without a deployable set, show the smallest satisficing one and why it cannot be deployed.
    const SearchResult shown = chosen || !search_options.deployable
                                   ? *design.search
                                   : searchKeyLineSets(network, [&] {
                                       SearchOptions any = search_options;
                                       any.deployable = false;
                                       return any;
                                     }());
    std::vector<KeyLineSet> found = shown.minimal;
    found.insert(found.end(), shown.satisficing.begin(), shown.satisficing.end());
    if (chosen) {
      design.key = *chosen;
    } else if (found.empty()) {
      design.key = KeyLineSet(network.numLines());
      design.reason = "no constraint-satisficing key line set was found";
    } else {
      // It passes Theorem 5.1 but cannot be deployed.
      design.key = *std::min_element(found.begin(), found.end(),
                                     [](const KeyLineSet& a, const KeyLineSet& b) { return a.size() < b.size(); });
      design.reason = "no constraint-satisficing key line set admits a Definition 6.6 placement (the smallest "
                      "satisficing set, {" + joinLineIds(network, design.key.lines()) + "}, is shown)";
    }
    if (!chosen && !design.search->complete) design.reason += " (the search stopped at its time limit or work budget)";
  }

  design.bounds = boundLineFlows(network, design.key, boundOptions(options));
  std::vector<std::string> undeployable;
  if (design.bounds.status == BoundsStatus::Ok) {
    KeyTension tension(network, design.key, design.bounds, options);
    for (const LineIndex l : design.key.lines()) {
      const auto best = bestDeployment(network, design.key, tension, l, options);
      if (!best) {
        undeployable.push_back(whyNotDeployable(network, design.key, l, options.placement));
        continue;
      }
      design.ced.push_back(*best);
      if (best->assignment.placement == Placement::Symmetric) {
        CedDesign mirror = *best;
        mirror.assignment = assignmentsFor(network, l, {best->assignment.bus, Placement::Symmetric}).back();
        tension.fill(mirror);
        design.ced.push_back(mirror);
      }
    }
  } else {
    for (const LineIndex l : design.key.lines()) {
      const std::string why = whyNotDeployable(network, design.key, l, options.placement);
      if (!why.empty()) undeployable.push_back(why);
    }
  }
  std::vector<bool> is_ced(network.numBuses(), false);
  for (const CedDesign& d : design.ced) is_ced[d.assignment.bus.value()] = true;
  for (std::size_t b = 0; b < network.numBuses(); ++b)
    if (network.bus(BusIndex{b}).kind == BusKind::Inverter && !is_ced[b]) design.droop_buses.push_back(BusIndex{b});

  addChecks(network, options, design, undeployable);
  design.valid = std::all_of(design.checks.begin(), design.checks.end(), [](const DesignCheck& c) { return c.pass; });
  if (!design.valid && design.reason.empty()) {
    for (const DesignCheck& c : design.checks)
      if (!c.pass) {
        design.reason = c.name + ": " + c.detail;
        break;
      }
  }
  return design;
}

}  // namespace cedplan
