#pragma once
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/analysis/placement.hpp"
#include "cedplan/analysis/tension.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// The search design uses by default: a proven-minimal key set among those that admit a
// Definition 6.6 placement (issue 4: `--deployable` by default in design).
[[nodiscard]] inline SearchOptions deployableMinimalSearch() {
  SearchOptions options;
  options.mode = SearchMode::Minimal;
  options.deployable = true;
  return options;
}

struct DesignOptions {
  std::optional<KeyLineSet> key;         // given key set; otherwise chosen by the search
  PlacementPolicy placement = PlacementPolicy::Auto;
  BoundMethod method = BoundMethod::Lp;  // the tightest valid method (issue 4)
  bool capacity_rows = true;             // lp: |P| <= B*V*V on every line
  double gamma_margin = 1.1;             // chosen gamma_max = required * margin (>= 1)
  double epsilon = 0.2;                  // ramp width of eq. (138), 0 < epsilon < 1
  SearchOptions search = deployableMinimalSearch();  // used when no key set is given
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

struct DesignCheck {
  std::string name;
  bool pass = false;
  std::string detail;
};

// A constraint-satisficing droop control configuration (Definitions 6.6, 6.7) and its checks.
struct Design {
  bool valid = false;
  KeyLineSet key;
  std::string key_source;               // "given" or "search"
  FlowBounds bounds;                    // Procedure 5.1 for `key`
  std::vector<CedDesign> ced;
  std::vector<BusIndex> droop_buses;    // inverters that stay plain droop
  std::vector<DesignCheck> checks;
  std::string reason;                   // why not valid (empty when valid)
  std::optional<SearchResult> search;   // when the key set came from the search
};

// Problems with the options themselves (gamma_margin < 1, epsilon outside (0,1), ...).
[[nodiscard]] std::vector<std::string> designOptionProblems(const DesignOptions& options);

// Key set, placement and gains: Theorem 5.1, Definitions 6.6 and 6.7, Lemma 6.1.
[[nodiscard]] Design designConfiguration(const Network& network, const DesignOptions& options);

}  // namespace cedplan
