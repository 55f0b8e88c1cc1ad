#pragma once
// The design chosen by its worst case (issue 11 item 6). Lemma 6.2 assumes every inverter's P_G
// stays within its rating over the whole range; the worst-case duty bound (duty_bounds.hpp)
// checks that for a finished configuration. Here the alternatives a design may take — the key
// set (the minimal deployable ones and those one line larger), the placement of every key line
// (symmetric, or asymmetric at either end, Definition 6.6) and the ramp width epsilon of eq.
// (138) — are each bounded, and the one kept is:
//   1. a valid design whose every inverter stays within its rating, with the least CED duty
//      (sum over CED inverters of the power they must supply and sink), or else
//   2. the valid design with the least rating_excess (how far the duties leave the ratings),
//      among those that keep every plain droop inverter within its range if any does (a droop
//      inverter outside its range voids the guarantees, Lemma 6.2: `run` says invalid; a CED
//      inverter that needs more is a rating to buy: needs_larger_ced_rating).
// Per key set and placement the epsilon is SPEC §9's: the largest candidate within rating, else
// the one with the least excess. Under PlacementPolicy::Auto the symmetric-only, asymmetric-only
// and mixed alternatives are each chosen the same way and the best of the three is kept, so
// `auto` is never worse than `symmetric` or `asymmetric` on the same network.
#include <cstddef>
#include <optional>
#include <vector>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/duty_bounds.hpp"
#include "cedplan/model/control_configuration.hpp"
#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// What the worst-case duty bound says of a configuration's ratings.
enum class RatingStatus {
  WithinRating,          // every inverter's duty bound lies in its [pg_min, pg_max]
  NeedsLargerCedRating,  // only CED inverters leave their rating
  DroopOutOfRange,       // some plain droop inverter is driven outside its range (Lemma 6.2 fails)
  NotBounded,            // no bound: the design is not valid, or the bound failed or was stopped
};
template <>
struct EnumNames<RatingStatus> {
  static constexpr std::array<EnumName<RatingStatus>, 4> entries{{{RatingStatus::WithinRating, "within_rating"}, {RatingStatus::NeedsLargerCedRating, "needs_larger_ced_rating"}, {RatingStatus::DroopOutOfRange, "droop_out_of_range"}, {RatingStatus::NotBounded, "not_bounded"}}};
};

// The rating figures of one bounded configuration.
struct RatingAssessment {
  RatingStatus status = RatingStatus::NotBounded;
  double rating_excess = 0.0;  // sum over inverters of supplyExcess + sinkExcess
  double ced_duty = 0.0;       // sum over CED inverters of max(0, supply) + max(0, -sink)
};
[[nodiscard]] RatingAssessment assessRating(const Network& network, const DutyBounds& duties);

struct RatedDesignOptions {
  // Candidate ramp widths (SPEC §9 'Rating'), largest first; DesignOptions::epsilon alone when fixed.
  std::vector<double> epsilons = {0.2, 0.15, 0.1, 0.07, 0.05, 0.03, 0.02, 0.01};
  bool fixed_epsilon = false;
  // Key sets compared: the minimal deployable ones and those one line larger, at most this many.
  std::size_t max_key_sets = 4;
  // Placements compared per key set: every combination of the lines' options up to this many;
  // beyond, the preferred placement and every change of one line's option from it.
  std::size_t max_placements = 16;
  // Designs (key set and placement) each enumeration visits at most: the work is bounded and the
  // same for a policy alone as inside `auto`, so `auto` still sees every design a pure policy does.
  std::size_t max_designs = 6;
  // The comparison bounds each alternative with at most this many LPs per extreme (a valid but
  // looser bound); the chosen one is bounded again with `duty` in full.
  std::size_t comparison_nodes = 200;
  std::size_t comparison_nodes_meshed = 20;
  DutyBoundOptions duty;  // its `stop` is the design's progress (deadline and stop requests)
};

// One alternative that was bounded.
struct DesignAlternative {
  KeyLineSet key;
  std::vector<CedAssignment> ced;  // the placement
  double epsilon = 0.0;
  RatingAssessment rating;
};

struct RatedDesign {
  Design design;                  // the chosen one (designConfiguration's when none could be bounded)
  ControlConfiguration control;   // its configuration, with the chosen epsilon
  DutyBounds duties;              // boundInverterDuties(control); empty when the design is not valid
  RatingAssessment rating;
  std::vector<DesignAlternative> alternatives;  // every alternative bounded, in the order tried
  std::optional<std::size_t> chosen;            // index into alternatives
  bool stopped = false;                         // a stop request or the deadline cut the comparison
};

// designConfiguration, then the comparison above. Precondition: optionProblems(options) is empty.
// options.search.time_limit bounds the whole of it (withWholeTimeLimit); a stop keeps the best
// alternative bounded so far.
[[nodiscard]] RatedDesign designByWorstCase(const Network& network, const DesignOptions& options,
                                            const RatedDesignOptions& rated = {});

}  // namespace cedplan
