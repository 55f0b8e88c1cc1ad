#pragma once
// Design of a constraint-satisficing droop control configuration (Theorem 5.1, Definitions 6.6
// and 6.7, Lemma 6.1), in four steps that keep their results: choose the key line set
// (selectKeySet), place CED inverters on its lines (placeKeyLines), size their gain bounds
// (sizeGains), check the whole (checkDesign). designConfiguration runs them in that order.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/analysis/placement.hpp"
#include "cedplan/analysis/tension.hpp"
#include "cedplan/model/control_configuration.hpp"
#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/options.hpp"

namespace cedplan {

struct DesignOptions {
  std::optional<KeyLineSet> key;  // given key set; otherwise chosen by the search
  // The search used when no key set is given: a proven-minimal key set among those that admit
  // a Definition 6.6 placement. Its bound options are the design's for every bound: kvl by
  // default (docs/lp-method.md §4: the angle law kept, rigorous for the lossless model, equal to
  // Procedure 5.1 on trees; on 100 generated 30-bus meshes it designs 98 where lp designs none).
  SearchOptions search = [] {
    SearchOptions options;
    options.mode = SearchMode::Minimal;
    options.bounds = BoundOptions{BoundMethod::Kvl};
    options.deployable = true;
    return options;
  }();
  PlacementPolicy placement = PlacementPolicy::Auto;
  double gamma_margin = 1.1;  // chosen gamma_max = eq. (157) bound x margin
  double epsilon = 0.2;       // ramp width of eq. (138)

  [[nodiscard]] const BoundOptions& bounds() const { return search.bounds; }

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    // --time-limit of design and run bounds the whole command (withWholeTimeLimit).
    const auto limits = [&](const OptionInfo& info, auto& value) {
      OptionInfo shown = info;
      if (std::string_view(info.name) == "time_limit")
        shown.description = "Stop after S seconds, the key line search after S/2 (what is not done is marked incomplete)";
      visit(shown, value);
    };
    visit(OptionInfo{"placement", "CED placement (Definition 6.6): auto prefers symmetric without an infinite bus"},
          self.placement);
    BoundOptions::forEachOption(self.search.bounds, visit);
    visit(OptionInfo{"search_mode", "How the key set is found when --key is not given"}, self.search.mode);
    SearchOptions::forEachLimit(self.search, limits);
    visit(OptionInfo{"gamma_margin", "gamma_max = eq. (157) bound x margin", OptionRule::atLeast(1.0)},
          self.gamma_margin);
    visit(OptionInfo{"epsilon", "Ramp width of eq. (138)", OptionRule::openInterval(0.0, 1.0)}, self.epsilon);
  }
};

// One CED inverter of the configuration with its enforcing gain bound.
struct CedDesign {
  CedAssignment assignment;
  TensionBounds tension;                       // the bounds gamma_max is computed from
  TensionBounds tension_sum;                   // eqs. (144)-(145) from the flow bounds
  std::optional<TensionBounds> tension_exact;  // lp: one LP each over the joint feasible set
  double gamma_max_required = 0.0;
  double gamma_max = 0.0;
  double epsilon = 0.0;
};

enum class KeySource { Given, Search };
template <>
struct EnumNames<KeySource> {
  static constexpr std::array<EnumName<KeySource>, 2> entries{{{KeySource::Given, "given"}, {KeySource::Search, "search"}}};
};

// What came of choosing the key set.
enum class KeySelectionOutcome {
  Given,           // DesignOptions::key
  Chosen,          // the smallest deployable satisficing set found, least gamma_max among equals
  NoneSatisficing, // the search found no satisficing set
  NoneDeployable,  // satisficing sets exist, none admits a placement: the smallest is shown
};

// Proven without a search (monotone test): keying every line without a network-bus end is not
// satisficing, so no deployable key set exists.
struct NoDeployableSetProof {
  std::size_t capable_lines = 0;  // lines with no network-bus end
  BoundMethod method = BoundMethod::Lp;
};

// Step 2: the Definition 6.6 placement of one key line (the options its policy allows) and
// step 3: the CED inverters chosen among them with their gains.
struct KeyLinePlacement {
  LineIndex line;
  std::vector<DeployOption> options;  // allowed deployments (under Auto, the preferred placement's)
  std::string why_not;                // placement's explanation when `options` is empty
};

// The key set with everything computed for it: its bounds, placements and sized CED inverters.
struct KeySetDeployment {
  KeyLineSet key;
  FlowBounds bounds;
  std::vector<KeyLinePlacement> placements;  // per key line, in line order
  std::vector<CedDesign> ced;                // a symmetric line has two entries
  [[nodiscard]] bool deployable() const;     // every key line has an option
  [[nodiscard]] double worstRequiredGamma() const;  // infinity when not deployable or unbounded
};

// Step 1's result.
struct KeySelection {
  KeySelectionOutcome outcome = KeySelectionOutcome::Given;
  KeySetDeployment deployment;          // of the chosen (or shown) key set
  std::optional<SearchResult> search;   // when the key set came from the search
  std::optional<NoDeployableSetProof> no_deployable_proof;
  std::optional<SearchResult> shown_search;  // NoneDeployable: the search without --deployable
};

enum class DesignCheckId { Theorem51, Definition66, Definition67, PmaxBelowCapacity, KeyLinesDeployable };
template <>
struct EnumNames<DesignCheckId> {
  static constexpr std::array<EnumName<DesignCheckId>, 5> entries{{{DesignCheckId::Theorem51, "theorem_5_1"}, {DesignCheckId::Definition66, "definition_6_6"}, {DesignCheckId::Definition67, "definition_6_7"}, {DesignCheckId::PmaxBelowCapacity, "pmax_below_capacity"}, {DesignCheckId::KeyLinesDeployable, "key_lines_deployable"}}};
};

// Why definition_6_7 failed, for the inverter `ced` of the design.
// Overflow: the bound is finite, but bound x gamma_margin is not (a huge --gamma-margin).
enum class GainProblem { None, LooserThanEq144, InfiniteTension, BelowRequired, Overflow, NoEnforcingInverter };

// One check of the finished design; the words are made by report/ (checkDetail).
struct DesignCheck {
  DesignCheckId id = DesignCheckId::Theorem51;
  bool pass = false;
  std::vector<LineIndex> lines;  // theorem_5_1: the failing lines (or the key-free cycle);
                                 // pmax_below_capacity: the violating lines
  std::string placement_problem; // definition_6_6 / key_lines_deployable: placement's explanation
  GainProblem gain_problem = GainProblem::None;  // definition_6_7
  std::size_t ced = 0;                           // definition_6_7: index into Design::ced
  double required_gamma = 0.0;                   // definition_6_7, BelowRequired
};

// A constraint-satisficing droop control configuration (Definitions 6.6, 6.7) and its checks.
struct Design {
  bool valid = false;
  KeyLineSet key;
  KeySource key_source = KeySource::Given;
  KeySelectionOutcome selection = KeySelectionOutcome::Given;
  FlowBounds bounds;                    // Procedure 5.1 for `key`
  std::vector<CedDesign> ced;
  std::vector<BusIndex> droop_buses;    // inverters that stay plain droop
  std::vector<DesignCheck> checks;
  double gamma_margin = 1.0;            // the margin the gains were sized with
  std::optional<SearchResult> search;   // when the key set came from the search
  std::optional<NoDeployableSetProof> no_deployable_proof;

  [[nodiscard]] const DesignCheck* firstFailedCheck() const;
};

// Step 1: the given key set, or the search's (Theorem 5.1 with the design's bounds).
[[nodiscard]] KeySelection selectKeySet(const Network& network, const DesignOptions& options);
// Step 2 (Definition 6.6): the allowed placements of every line of `key`.
[[nodiscard]] std::vector<KeyLinePlacement> placeKeyLines(const Network& network, const KeyLineSet& key,
                                                          PlacementPolicy policy);
// Step 3 (Lemma 6.1, Definition 6.7): per placed line the deployment needing the least
// gamma_max (tension bounds from `bounds`, with lp also the exact LP), its mirror if symmetric.
[[nodiscard]] std::vector<CedDesign> sizeGains(const Network& network, const KeyLineSet& key, const FlowBounds& bounds,
                                               const std::vector<KeyLinePlacement>& placements,
                                               const DesignOptions& options);
// Steps 2 and 3 for a key set whose placements are already made (each KeyLinePlacement's options
// are the ones sizeGains may choose among).
[[nodiscard]] KeySetDeployment deployPlaced(FlowBoundEvaluator& evaluator, const KeyLineSet& key,
                                            std::vector<KeyLinePlacement> placements, const DesignOptions& options);
// Among the search's candidates, the smallest satisficing set that admits a Definition 6.6
// placement under options.placement; among equals the one needing the least gamma_max, then the
// first in search order. Its deployment is kept. None when no candidate is deployable.
[[nodiscard]] std::optional<KeySetDeployment> chooseKeySet(FlowBoundEvaluator& evaluator, const SearchResult& search,
                                                           const DesignOptions& options);
// Steps 2 and 3 with the bounds, for one key set; `evaluator` bounds the design's network with
// options.bounds() (one per network, reused across the candidate key sets).
[[nodiscard]] KeySetDeployment deployKeySet(FlowBoundEvaluator& evaluator, const KeyLineSet& key,
                                            const DesignOptions& options);
// Step 4: Theorem 5.1, Definitions 6.6 and 6.7, Lemma 3.4 and deployability, on the result.
[[nodiscard]] std::vector<DesignCheck> checkDesign(const Network& network, const Design& design,
                                                   const std::vector<KeyLinePlacement>& placements);

// Share of a design's or run's --time-limit that the key line search may use; the rest is for
// the bounds of the chosen set, the gains and (run) the rating and the verification.
inline constexpr double kSearchShareOfTimeLimit = 0.5;
// A design's search.time_limit S read as the limit of the whole design: search.progress gets a
// deadline S from now (every later step stops at it, marked incomplete) and the search S/2.
// Unchanged without a time limit (the search then stops at its default_time_limit).
[[nodiscard]] DesignOptions withWholeTimeLimit(const DesignOptions& options);

// Step 4 on a finished selection: the Design with its checks (designConfiguration without the
// search). `options` already carries its whole time limit (withWholeTimeLimit).
[[nodiscard]] Design assembleDesign(const Network& network, const DesignOptions& options, KeySelection selection);

// Key set, placement and gains: Theorem 5.1, Definitions 6.6 and 6.7, Lemma 6.1.
// Precondition: optionProblems(options) is empty. search.time_limit bounds the whole design
// (withWholeTimeLimit); a stop leaves the design not valid, its bounds status Stopped.
[[nodiscard]] Design designConfiguration(const Network& network, const DesignOptions& options);

// The configuration a design deploys: one entry per CED inverter (Definitions 6.6, 6.7).
[[nodiscard]] ControlConfiguration controlFromDesign(const Design& design);

}  // namespace cedplan
