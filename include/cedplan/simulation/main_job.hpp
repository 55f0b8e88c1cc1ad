#pragma once
// The main job of `cedplan run`: design (Theorem 5.1, Definitions 6.6/6.7), rating-aware choice
// of epsilon (SPEC §9 'Rating'), then verification of every scenario under the configuration and
// under plain droop, and one verdict.
#include "cedplan/model/enum_names.hpp"
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/duty_bounds.hpp"
#include "cedplan/analysis/rated_design.hpp"
#include "cedplan/analysis/remedies.hpp"
#include "cedplan/simulation/ced_rating.hpp"
#include "cedplan/simulation/verification.hpp"

namespace cedplan {

struct MainJobOptions {
  DesignOptions design;  // design.epsilon is the design's starting ramp width (see epsilon)
  VerificationOptions verification;
  std::optional<double> epsilon;  // a fixed ramp width for every CED line, instead of the rating-aware search
  // Reported to and asked by every stage (it replaces design.search.progress and
  // verification.progress); a stop request ends the job after the current step, interrupted.
  // design.search.time_limit, when given, bounds the whole job the same way (the search gets
  // half of it, kSearchShareOfTimeLimit).
  Progress progress;
  // `run --config`: verify this configuration instead of designing one (no key line search, no
  // gain sizing, no remedies); its single-line inverters are rated by the worst-case duty bound,
  // an all-incident-line inverter (eq. (51)) by the simulations only.
  std::optional<ControlConfiguration> configuration;

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    DesignOptions::forEachOption(self.design, [&](const OptionInfo& info, auto& value) {
      if (std::string_view(info.name) != "epsilon") visit(info, value);  // run's --epsilon is the one below
    });
    visit(OptionInfo{"epsilon", "Fix the ramp width of eq. (138) (default: the largest candidate within rating)",
                     OptionRule::openInterval(0.0, 1.0)},
          self.epsilon);
    VerificationOptions::forEachOption(self.verification, visit);
  }
};

enum class Verdict {
  Valid,                 // every scenario held under CED, every CED inverter within its rating
  NeedsLargerCedRating,  // every scenario held, but some CED inverter needs the stated rating
  Invalid,               // no valid design, or some scenario failed under CED
  Interrupted,           // stopped on request before every scenario was verified: not known
};
template <>
struct EnumNames<Verdict> {
  static constexpr std::array<EnumName<Verdict>, 4> entries{{{Verdict::Valid, "valid"}, {Verdict::NeedsLargerCedRating, "needs_larger_ced_rating"}, {Verdict::Invalid, "invalid"}, {Verdict::Interrupted, "interrupted"}}};
};

// One reason why the verdict is not Valid; the words are made by report/ (verdictReasons).
enum class VerdictReasonKind {
  Interrupted,       // stopped before every scenario was verified
  DesignInvalid,     // the design is not valid (Design::checks, Design::selection)
  CedRunFailed,      // scenario `scenario` under CED: the simulation failed (its status, message)
  CedNotSynchronized,
  CedInconclusive,   // scenario `scenario` under CED had not settled by its end (too short for its time scale)
  CedLineExceeded,   // scenario `scenario` under CED: `line` exceeded pmax
  VerificationProblem,  // Verification::problems[problem]
  CedUnderRated,     // RatingResult::choices[choice] is not within rating (its worst-case duty bound)
  DroopOverRated,    // MainJob::duties.inverters[inverter], a droop inverter, is driven outside its rating
  DutyBoundFailed,   // the worst-case duty bound could not be computed (MainJob::duties.message)
};

struct VerdictReason {
  VerdictReasonKind kind = VerdictReasonKind::DesignInvalid;
  std::size_t scenario = 0;  // index into Verification::scenarios
  LineIndex line;
  std::size_t problem = 0;   // index into Verification::problems
  std::size_t choice = 0;    // index into RatingResult::choices
  std::size_t inverter = 0;  // index into MainJob::duties.inverters
};

struct MainJob {
  Design design;
  RatingResult rating;           // epsilon and gamma_max per CED inverter; ratings needed from `duties`
                                 // (designByWorstCase chose them; rating.duties stays empty)
  // Worst-case steady P_G of every inverter under rating.control over the whole range (a bound;
  // rating.choices[].rating_min/max and within_rating come from it, not from samples).
  DutyBounds duties;
  double rating_excess = 0.0;    // sum over inverters of how far their duty bound leaves their rating
  // The alternatives designByWorstCase bounded (key set, placement, epsilon) and the one chosen.
  std::vector<DesignAlternative> alternatives;
  std::optional<std::size_t> chosen_alternative;
  // What to change when the verdict is not valid (issue 11 item 7): computed when the design is
  // not valid or some duty leaves its rating; empty otherwise.
  RemedySearch remedies;
  Verification verification;
  Verdict verdict = Verdict::Invalid;
  std::vector<VerdictReason> reasons;  // why the verdict is not Valid, in the order found
  bool interrupted = false;            // stopped early; verification.scenarios is a prefix
  StopCause stopped_by = StopCause::None;  // why, when interrupted: a stop request or the --time-limit
  // MainJobOptions::configuration was verified: `design` only records its key lines (valid, no
  // CED designs, no checks) and rating.control is the given configuration.
  bool configuration_given = false;
};

[[nodiscard]] MainJob runMainJob(const Network& network, const MainJobOptions& options);

}  // namespace cedplan
