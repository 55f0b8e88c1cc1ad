#pragma once
// Remedies (issue 11 item 7): what to change in the network file when a design is not valid or
// its inverters need more than their ratings, each with the numbers that make it work.
//
// - rate_ced_inverter / rate_droop_inverter: the rating [pg_min, pg_max] an inverter needs, from
//   the worst-case duty bound (duty_bounds.hpp). In this model the rating is also the set-point
//   box of the range (Definition 5.1), so a wider rating widens the range and with it the duty:
//   the rating is iterated to a fixed point (rating = bound of the re-rated network).
// - narrow_range: a bus quantity (pl_max, pg_max, pg_min) and the limit that brings a duty bound
//   within rating, found by bisection on the limit with the duty bound as oracle (the bound is
//   monotone in the box). Where a device cannot absorb (pg_min >= 0) this replaces a rating
//   that would ask it to.
// - change_placement: another --placement whose design is valid, or needs less extra rating.
// - uprate_line: raise a line's pmax to its flow bound (and B where that bound reaches the
//   capacity B*V*V, Lemma 3.4) so that a deployable key set suffices.
// - add_ced_inverter: where no satisficing key set can be deployed, the smallest set of passive
//   buses that, given CED-capable inverters, makes one deployable, each with the line it serves
//   and the duty it needs (the fixed point of its duty bound); applying them makes the design valid.
//
// Remedies with the same `alternative` are meant to be applied together (applyRemedies);
// different alternatives are independent ways out.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/duty_bounds.hpp"
#include "cedplan/analysis/rated_design.hpp"
#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/progress.hpp"

namespace cedplan {

enum class RemedyKind { RateCedInverter, RateDroopInverter, ChangePlacement, UprateLine, NarrowRange, AddCedInverter };
template <>
struct EnumNames<RemedyKind> {
  static constexpr std::array<EnumName<RemedyKind>, 6> entries{{{RemedyKind::RateCedInverter, "rate_ced_inverter"},
                                                                {RemedyKind::RateDroopInverter, "rate_droop_inverter"},
                                                                {RemedyKind::ChangePlacement, "change_placement"},
                                                                {RemedyKind::UprateLine, "uprate_line"},
                                                                {RemedyKind::NarrowRange, "narrow_range"},
                                                                {RemedyKind::AddCedInverter, "add_ced_inverter"}}};
};

// The bus quantity a narrow_range remedy limits (Definition 5.1's box).
enum class RangeQuantity { PgMin, PgMax, PlMax };
template <>
struct EnumNames<RangeQuantity> {
  static constexpr std::array<EnumName<RangeQuantity>, 3> entries{
      {{RangeQuantity::PgMin, "pg_min"}, {RangeQuantity::PgMax, "pg_max"}, {RangeQuantity::PlMax, "pl_max"}}};
};

struct Remedy {
  RemedyKind kind = RemedyKind::RateCedInverter;
  std::size_t alternative = 0;       // remedies with the same number are applied together
  std::optional<BusIndex> bus;       // rate_*, narrow_range, add_ced_inverter, change_placement (the CED end)
  std::optional<LineIndex> line;     // uprate_line, change_placement, add_ced_inverter (the key line it serves)
  // rate_*, add_ced_inverter: the rating (= set-point range) to give the inverter, p.u.
  double pg_min = 0.0;
  double pg_max = 0.0;
  // rate_*: the worst-case duty under the present range, the rating a device needs if its
  // set-points stay where they are (the file cannot say that: pg_min/pg_max are both).
  double duty_min = 0.0;
  double duty_max = 0.0;
  // add_ced_inverter: the droop gain R of the new inverter (rad/s per p.u.), and whether it is
  // the CED inverter of `line` (false: the plain droop far end of an asymmetric key line).
  double droop_gain = 0.0;
  bool enforces_line = true;
  // uprate_line: the new pmax, and the new B where pmax would reach the capacity B*V*V.
  double pmax = 0.0;
  std::optional<double> susceptance;
  // narrow_range: bus quantity <= limit (pl_max, pg_max) or >= limit (pg_min).
  RangeQuantity quantity = RangeQuantity::PlMax;
  double limit = 0.0;
  // change_placement: the policy to design with.
  PlacementPolicy placement = PlacementPolicy::Auto;
  std::string why;  // one line, with the numbers
};

// How far the remedies' own searches go, and the rules of the ranges they propose.
struct RemedyOptions {
  // add_ced_inverter: at most this many added inverters, and this many bus sets tried.
  std::size_t max_added_inverters = 3;
  std::size_t max_bus_sets = 400;
  // add_ced_inverter: the bus set loop stops (incomplete) once this many seconds have passed;
  // unset: the design search's default_time_limit when the design's search has neither a time
  // limit nor a work budget (each candidate's search may take that long: 400 of them would not
  // end), else no limit of its own (the command's --time-limit, via progress, still applies).
  std::optional<double> bus_set_time_limit;
  // Fixed-point passes (rating = duty bound of the re-rated network) before giving up.
  std::size_t max_duty_iterations = 25;
  // Ratings are rounded outward to a multiple of this (p.u.): readable numbers in the file, and
  // a margin over the bound's own tolerance.
  double rating_step = 1e-4;
  // narrow_range: bisection steps on a limit (the interval halves each step).
  std::size_t bisection_steps = 30;
  DutyBoundOptions duty;
  // Looked at between designs and duty bounds; a stop ends the search with what was found.
  Progress progress;
};

// What the deployability search did (add_ced_inverter / uprate_line).
struct RemedySearch {
  std::vector<Remedy> remedies;
  bool complete = true;          // every bus set up to the found size (or the caps) was tried
  std::size_t bus_sets_tried = 0;
  std::size_t designs = 0;       // designConfiguration calls made
  std::string note;              // why nothing was found, when nothing was
};

// A duty bound that leaves its rating limit `limit` by `excess` (bound - pg_max, or pg_min -
// bound) counts as within it up to the bound's branch-and-bound tolerance, relative to the limit
// (the bound is proven only to that), and never below kDutyBoundSlack.
[[nodiscard]] bool withinDutyTolerance(double excess, double limit, const DutyBoundOptions& options);

// Lemma 6.2's assumption: rate_ced_inverter / rate_droop_inverter for every inverter whose duty
// bound (`duties`, of `control` on `network`) leaves its rating. The rating is also the
// set-point box, so it is iterated to the fixed point of the re-rated network under the same
// configuration (rating = duty bound, rounded outward); duty_min/max keep the first bound.
// Where a device cannot absorb (pg_min >= 0 and a negative sink bound) a narrow_range remedy
// instead (narrowRangeRemedy). Empty when every duty is within rating, or no fixed point was
// reached within options.max_duty_iterations.
[[nodiscard]] std::vector<Remedy> ratingRemedies(const Network& network, const ControlConfiguration& control,
                                                 const DutyBounds& duties, const RemedyOptions& options = {});

// The narrow_range remedy that brings the sink (sink = true) or supply duty of `bus` within its
// rating under `control`: the quantity among every bus's pl_max, pg_max and pg_min whose limit
// removes the least of its own range, by bisection with the duty bound as oracle. None if no
// single quantity does.
[[nodiscard]] std::optional<Remedy> narrowRangeRemedy(const Network& network, const ControlConfiguration& control,
                                                      BusIndex bus, bool sink, const RemedyOptions& options = {});

// change_placement: for an invalid design, the first other placement policy whose design is
// valid; for a valid one, each key line's other Definition 6.6 deployments (one line at a time,
// the rest as designed), compared by the total duty excess of all inverters over their ratings
// (worst-case duty bounds of both, under the design's epsilon). The best that lowers the excess.
[[nodiscard]] std::vector<Remedy> placementRemedies(const Network& network, const DesignOptions& options,
                                                    const Design& design, const RemedyOptions& remedy_options = {});

// uprate_line where no deployable key set exists, or pmax >= capacity (Lemma 3.4): keep the
// deployable lines of the shown key set and raise the pmax of every line they leave above its
// limit to its flow bound (B too where the bound reaches B*V*V), iterated until that key set is
// satisficing; verified by a design of the uprated network. Empty when that does not work.
[[nodiscard]] std::vector<Remedy> uprateRemedies(const Network& network, const DesignOptions& options,
                                                 const Design& design, const RemedyOptions& remedy_options = {});

// add_ced_inverter (Definitions 6.2, 6.6): when the design found no deployable key set (or its
// given one cannot be deployed), the smallest set of passive buses whose conversion to inverters
// (R: the median of the network's) makes a satisficing key set deployable, each with the rating
// its duty bound needs (the fixed point, as for ratingRemedies, with a new design each pass),
// verified by a valid design. Bus sets are tried by size, then in bus order; among equals the
// least total added range wins. Past max_bus_sets, the passive ends of the shown key set are
// tried (complete = false). A stop request (remedy_options.progress or the design's) ends it.
[[nodiscard]] RemedySearch addInverterRemedies(const Network& network, const DesignOptions& options,
                                               const RemedyOptions& remedy_options = {});

// Every remedy for a finished design: rating (and narrow_range) and placement remedies when its
// duties leave ratings, add_ced_inverter and uprate_line when it found no deployable key set.
// `duties` is boundInverterDuties of `control` (the design's configuration, with run's epsilon);
// both are ignored for an invalid design.
[[nodiscard]] RemedySearch designRemedies(const Network& network, const DesignOptions& options, const Design& design,
                                          const ControlConfiguration& control, const DutyBounds& duties,
                                          const RemedyOptions& remedy_options = {});

// designRemedies for a design chosen by its worst case (rated_design.hpp) when it is not valid or
// its duties leave a rating; empty otherwise. Looks at options.search.progress.
[[nodiscard]] RemedySearch remediesFor(const Network& network, const DesignOptions& options, const RatedDesign& rated);

// The network with `remedies` applied (all of them, whatever their alternative): buses re-rated
// or converted to inverters, lines uprated, ranges narrowed. change_placement changes no file
// content (it is a design option) and is skipped.
[[nodiscard]] Network applyRemedies(const Network& network, const std::vector<Remedy>& remedies);

}  // namespace cedplan
