// Rating-aware choice of epsilon per CED line (SPEC §9 'Rating').
//
// How several CED inverters interact: the inverters of one line (two under a symmetric
// placement) share one epsilon, since Definition 6.7's symmetric bound and Lemma 6.4 assume the
// same gain at both ends; lines are searched one at a time in configuration order, and every
// candidate is judged on all duties re-evaluated under the whole configuration. A candidate is
// admissible only if no other inverter that was within its rating leaves it and no point loses
// its steady state; so the set of inverters within rating only grows. A line none of whose
// candidates works takes the admissible one needing the least extra rating. A pass that changes
// no epsilon ends the search (at most rating_tolerance::kMaxPasses passes), so a line that could
// not be fixed is tried again once the others have moved.
//
// gamma_max is not searched: eq. (157) does not depend on epsilon, and a larger gamma_max raises
// gamma(|P|) pointwise, so the line settles lower and the CED inverter must make up more. The
// least admissible value, the Definition 6.7 bound times the margin, is therefore kept.
#include "cedplan/simulation/ced_rating.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <optional>
#include <string>

#include "ced_rating_reason.hpp"

namespace cedplan {

namespace {

namespace tol = rating_tolerance;

// The CED entries enforcing one line.
struct LineGroup {
  LineIndex line;
  std::vector<std::size_t> entries;
  double design_epsilon = 0.2;
  std::string violation_at_design;  // set when the group is first searched
};

std::vector<LineGroup> groupByLine(const ControlConfiguration& control) {
  std::vector<LineGroup> groups;
  for (std::size_t j = 0; j < control.ced.size(); ++j) {
    const auto same = std::find_if(groups.begin(), groups.end(),
                                   [&](const LineGroup& g) { return g.line == control.ced[j].line; });
    if (same != groups.end()) {
      same->entries.push_back(j);
    } else {
      groups.push_back({control.ced[j].line, {j}, control.ced[j].epsilon, {}});
    }
  }
  return groups;
}

bool groupWithin(const CedDutyReport& report, const LineGroup& group) {
  return std::all_of(group.entries.begin(), group.entries.end(),
                     [&](std::size_t j) { return report.duties[j].within_rating; });
}

double groupShortfall(const CedDutyReport& report, const LineGroup& group) {
  double total = 0.0;
  for (const std::size_t j : group.entries)
    total += report.duties[j].supply_shortfall + report.duties[j].sink_shortfall;
  return total;
}

// No inverter outside `group` within rating under `before` leaves it under `after`, and every
// point solved under `before` is solved under `after`.
bool admissible(const CedDutyReport& before, const CedDutyReport& after, const LineGroup& group) {
  for (std::size_t j = 0; j < before.duties.size(); ++j) {
    const bool in_group = std::find(group.entries.begin(), group.entries.end(), j) != group.entries.end();
    if (!in_group && before.duties[j].within_rating && !after.duties[j].within_rating) return false;
  }
  return std::includes(before.unsolved_points.begin(), before.unsolved_points.end(),
                       after.unsolved_points.begin(), after.unsolved_points.end());
}

ControlConfiguration withEpsilon(ControlConfiguration control, const LineGroup& group, double epsilon) {
  for (const std::size_t j : group.entries) control.ced[j].epsilon = epsilon;
  return control;
}

std::vector<double> descendingCandidates(std::vector<double> epsilons) {
  std::sort(epsilons.begin(), epsilons.end(), std::greater<>());
  epsilons.erase(std::unique(epsilons.begin(), epsilons.end()), epsilons.end());
  return epsilons;
}

// violations() of the entries of `group` other than `entry`.
std::string partnerViolation(const Network& network, const CedDutyReport& report, const LineGroup& group,
                             std::size_t entry) {
  std::vector<std::size_t> others;
  std::copy_if(group.entries.begin(), group.entries.end(), std::back_inserter(others),
               [entry](std::size_t j) { return j != entry; });
  return rating_detail::violations(network, report, others);
}

struct SearchState {
  ControlConfiguration control;
  CedDutyReport report;
};

// One line's search: the largest admissible candidate keeping its inverters within rating, else
// the admissible one needing the least extra rating (the current epsilon unless one needs
// kDutySlack less). Returns whether the epsilon changed.
bool searchLine(const Network& network, const std::vector<RangePoint>& points,
                const std::vector<double>& candidates, LineGroup& group, SearchState& state,
                const Progress& progress, std::uint64_t& evaluations) {
  if (group.violation_at_design.empty())
    group.violation_at_design = rating_detail::violations(network, state.report, group.entries);
  const double current = state.control.ced[group.entries.front()].epsilon;
  std::optional<SearchState> best;
  double best_shortfall = groupShortfall(state.report, group);
  for (const double epsilon : candidates) {
    if (epsilon == current) continue;
    if (progress.stopRequested()) break;
    SearchState trial{withEpsilon(state.control, group, epsilon), {}};
    trial.report = cedDuties(network, trial.control, points);
    progress.advance(ProgressStage::Rating, ++evaluations, 0);
    if (!admissible(state.report, trial.report, group)) continue;
    if (groupWithin(trial.report, group)) {
      best = std::move(trial);
      break;
    }
    const double shortfall = groupShortfall(trial.report, group);
    if (shortfall < best_shortfall - tol::kDutySlack) {
      best_shortfall = shortfall;
      best = std::move(trial);
    }
  }
  if (!best) return false;
  state = std::move(*best);
  return true;
}

}  // namespace

std::vector<OptionProblem> ratingOptionProblems(const RatingOptions& options) {
  std::vector<OptionProblem> problems;
  if (options.epsilons.empty()) problems.push_back({"epsilons", "[]", "at least one candidate"});
  constexpr OptionRule kRamp = OptionRule::openInterval(0.0, 1.0);
  for (std::size_t i = 0; i < options.epsilons.size(); ++i) {
    const std::string name = "epsilons[" + std::to_string(i) + "]";
    if (!kRamp.accepts(options.epsilons[i]))
      problems.push_back({name, optionValueText(options.epsilons[i]), kRamp.describe(name)});
  }
  return problems;
}

// SPEC §9 'Rating' on the Definition 6.7 configuration (Lemma 6.2's range assumption).
RatingResult rateCedInverters(const Network& network, const Design& design,
                              const std::vector<RangePoint>& points, const RatingOptions& options) {
  RatingResult result;
  result.control = controlFromDesign(design);
  const std::vector<OptionProblem> option_problems = ratingOptionProblems(options);
  for (const OptionProblem& p : option_problems) result.problems.push_back(p.message());
  if (!design.valid) result.problems.push_back("the design is not valid");
  for (std::size_t j = 0; j < design.ced.size(); ++j)
    result.control.ced[j].gamma_max = std::max(1.0, design.ced[j].gamma_max_required * design.gamma_margin);
  const std::vector<std::string> control_problems = controlProblems(network, result.control);
  result.problems.insert(result.problems.end(), control_problems.begin(), control_problems.end());
  if (!option_problems.empty() || !control_problems.empty()) return result;

  const std::vector<double> candidates = descendingCandidates(options.epsilons);
  std::vector<LineGroup> groups = groupByLine(result.control);
  options.progress.advance(ProgressStage::Rating, 0, 0);
  SearchState state{result.control, cedDuties(network, result.control, points)};
  std::uint64_t evaluations = 1;
  options.progress.advance(ProgressStage::Rating, evaluations, 0);
  for (int pass = 0; pass < tol::kMaxPasses; ++pass) {
    bool changed = false;
    for (LineGroup& group : groups)
      if (!groupWithin(state.report, group))
        changed = searchLine(network, points, candidates, group, state, options.progress, evaluations) || changed;
    if (!changed) break;
  }

  result.choices.resize(state.control.ced.size());
  for (const LineGroup& group : groups) {
    for (const std::size_t j : group.entries) {
      const CedDuty& duty = state.report.duties[j];
      const CedControl& ced = state.control.ced[j];
      const Bus& bus = network.bus(duty.bus);
      const rating_detail::ChoiceFacts facts{duty,
                                             ced,
                                             group.design_epsilon,
                                             design.ced[j].gamma_max_required,
                                             design.gamma_margin,
                                             candidates.back(),
                                             std::max(candidates.front(), group.design_epsilon),
                                             group.violation_at_design,
                                             group.entries.size() > 1,
                                             partnerViolation(network, state.report, group, j)};
      result.choices[j] = {duty.bus,
                           duty.line,
                           ced.epsilon,
                           ced.gamma_max,
                           duty.within_rating,
                           std::min(bus.pg_min, duty.pg_min_needed),
                           std::max(bus.pg_max, duty.pg_max_needed),
                           rating_detail::choiceReason(network, facts)};
    }
  }
  result.control = state.control;
  result.duties = state.report.duties;
  result.problems.insert(result.problems.end(), state.report.problems.begin(), state.report.problems.end());
  result.all_within_rating =
      result.problems.empty() && std::all_of(result.duties.begin(), result.duties.end(),
                                             [](const CedDuty& d) { return d.within_rating; });
  return result;
}

}  // namespace cedplan
