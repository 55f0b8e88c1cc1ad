#pragma once
// The main job of `cedplan run`: design (Theorem 5.1, Definitions 6.6/6.7), rating-aware choice
// of epsilon (SPEC §9 'Rating'), then verification of every scenario under the configuration and
// under plain droop, and one verdict.
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/design.hpp"
#include "cedplan/simulation/ced_rating.hpp"
#include "cedplan/simulation/verification.hpp"

namespace cedplan {

struct MainJobOptions {
  DesignOptions design;
  VerificationOptions verification;
  std::optional<double> fixed_epsilon;  // use this epsilon instead of the rating-aware search
  // Reported to and asked by every stage (it replaces design.search.progress and
  // verification.progress); a stop request ends the job after the current step, interrupted.
  Progress progress;
};

enum class Verdict {
  Valid,                 // every scenario held under CED, every CED inverter within its rating
  NeedsLargerCedRating,  // every scenario held, but some CED inverter needs the stated rating
  Invalid,               // no valid design, or some scenario failed under CED
  Interrupted,           // stopped on request before every scenario was verified: not known
};
[[nodiscard]] const char* toString(Verdict verdict);

struct MainJob {
  Design design;
  RatingResult rating;           // epsilon and gamma_max per CED inverter, duties, ratings needed
  Verification verification;
  Verdict verdict = Verdict::Invalid;
  std::vector<std::string> reasons;  // why the verdict is not Valid
  bool interrupted = false;          // stopped by options.progress; verification.scenarios is a prefix
};

[[nodiscard]] MainJob runMainJob(const Network& network, const MainJobOptions& options);

}  // namespace cedplan
