#pragma once
// Rating-aware design (SPEC §9 'Rating'). Lemma 6.2 assumes every inverter's P_G stays in its
// [pg_min, pg_max]; with the ramp of eq. (138) an enforced line settles below pmax and its CED
// inverter makes up the rest. Here: the steady power each CED inverter must supply and sink over
// a set of operating points, and the ramp width epsilon per CED line that keeps it in range, or
// the rating it needs when no candidate does. Units: p.u.
#include <cstddef>
#include <string>
#include <vector>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/range_points.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/options.hpp"
#include "cedplan/model/progress.hpp"
#include "cedplan/model/bounded_gain.hpp"

namespace cedplan {

namespace rating_tolerance {

// Slack (p.u.) when comparing a steady P_G with [pg_min, pg_max]: the equilibrium's power
// mismatch is < 1e-11 per bus, so P_G from the power balance is exact to ~1e-10; 1e-9 is above
// that noise and far below any rating decision.
inline constexpr double kDutySlack = 1e-9;

// Passes over the CED lines of the search; a pass that changes no epsilon ends it. Two lines
// interact only through the flows they shift onto each other, so a second pass settles them;
// the third is a guard.
inline constexpr int kMaxPasses = 3;

}  // namespace rating_tolerance

// One CED inverter over a set of steady operating points.
struct CedDuty {
  BusIndex bus;
  LineIndex line;
  double pg_max_needed = 0.0;  // most power it must supply: max steady P_G over the points
  double pg_min_needed = 0.0;  // most it must sink: min steady P_G
  std::string supply_point;    // names of the points attaining them
  std::string sink_point;
  double max_abs_flow = 0.0;      // max steady |P| of its line seen from its end
  std::size_t points_solved = 0;  // points with a steady state (the duty is over these)
  bool within_rating = true;      // [pg_min_needed, pg_max_needed] in [pg_min, pg_max] +- kDutySlack
  double supply_shortfall = 0.0;  // max(0, pg_max_needed - pg_max)
  double sink_shortfall = 0.0;    // max(0, pg_min - pg_min_needed)
};

// The duties of every CED entry of a configuration (in configuration order).
struct CedDutyReport {
  std::vector<CedDuty> duties;
  std::vector<std::size_t> unsolved_points;  // indices of points with no steady state, ascending
  std::vector<std::string> problems;         // one message per unsolved or malformed point
};

// The epsilon and gamma_max chosen for one CED inverter, and why.
struct CedRatingChoice {
  BusIndex bus;
  LineIndex line;
  double epsilon = 0.2;
  double gamma_max = 1.0;
  bool within_rating = true;
  double rating_min = 0.0;  // the rating it needs: [min(pg_min, pg_min_needed),
  double rating_max = 0.0;  //                       max(pg_max, pg_max_needed)]
  std::string reason;
};

struct RatingOptions {
  std::vector<double> epsilons = {0.2, 0.15, 0.1, 0.07, 0.05, 0.03, 0.02, 0.01};  // each in (0, 1)
  // gamma_max = eq. (157) bound x Design::gamma_margin (the margin the design was sized with)
  // Duty evaluations over all points (stage Rating, total unknown); a stop request ends the
  // epsilon search with the candidates chosen so far.
  Progress progress;
};

struct RatingResult {
  ControlConfiguration control;          // the configuration to deploy (epsilon, gamma_max per entry)
  std::vector<CedDuty> duties;           // under `control`, per CED entry
  std::vector<CedRatingChoice> choices;  // per CED entry
  bool all_within_rating = false;        // every duty within rating and every point solved
  std::vector<std::string> problems;     // unsolved points under `control`, invalid input
};

// Every problem with the options ("epsilons[2] = 1.5: must satisfy 0 < epsilons[2] < 1").
[[nodiscard]] std::vector<OptionProblem> ratingOptionProblems(const RatingOptions& options);

// Steady-state duty of each CED inverter of `control` over `points`: the equilibrium of each
// point's inputs under the Definition 6.7 configuration with the gain of eq. (138). Points
// without a steady state are reported, not rated. Precondition: checkNetwork(network) is empty.
// An invalid `control` or a point of the wrong size is a problem, never a throw.
[[nodiscard]] CedDutyReport cedDuties(const Network& network, const ControlConfiguration& control,
                                      const std::vector<RangePoint>& points);

// SPEC §9 'Rating': per CED line, the largest candidate epsilon for which its inverter(s) stay
// within rating over `points` (gamma_max = required * margin, never below the Definition 6.7
// bound); else the candidate needing the least extra rating, and the rating needed. Lines are
// searched in configuration order, every duty re-evaluated after each change (see the .cpp).
[[nodiscard]] RatingResult rateCedInverters(const Network& network, const Design& design,
                                            const std::vector<RangePoint>& points,
                                            const RatingOptions& options);

}  // namespace cedplan
