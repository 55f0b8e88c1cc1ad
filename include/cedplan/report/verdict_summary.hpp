#pragma once
// The verdict of `cedplan run` as one typed value (issue 11 item 5): built once from the job,
// written as the JSON report's `verdict`, read back from it by the HTML report, and rendered as
// the CLI summary, so that the three cannot say different things.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/rated_design.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/simulation/main_job.hpp"

namespace cedplan {

// What ran in each scenario: the designed configuration and plain droop, or plain droop alone
// (no valid design: the run is an audit of the network as it is).
enum class VerifiedControl { Ced, DroopOnly };
template <>
struct EnumNames<VerifiedControl> {
  static constexpr std::array<EnumName<VerifiedControl>, 2> entries{{{VerifiedControl::Ced, "ced"}, {VerifiedControl::DroopOnly, "droop_only"}}};
};

// One inverter whose worst-case duty bound leaves its rating.
struct RatingNeed {
  std::string bus;
  bool ced = false;  // a CED inverter (else plain droop)
  double pg_min = 0.0, pg_max = 0.0;      // its rating in the file
  double duty_min = 0.0, duty_max = 0.0;  // the bound over the range
  bool proven = false;                    // attained (radial), else a safe bound only
  bool operator==(const RatingNeed&) const = default;
};

struct WorstLoading {
  std::string line;
  std::string scenario;
  double ratio = 0.0;  // max |P| / pmax
  bool operator==(const WorstLoading&) const = default;
};

struct VerdictSummary {
  Verdict status = Verdict::Invalid;
  VerifiedControl control = VerifiedControl::Ced;
  bool design_valid = false;
  std::size_t ced_inverters = 0;        // in the verified configuration
  std::size_t scenarios = 0;            // verified
  std::optional<std::size_t> scenarios_planned;  // when interrupted
  std::size_t ced_held = 0;             // judged scenarios where the configuration held (CED control only)
  std::size_t ced_failures = 0;
  std::size_t rating_failures = 0;      // scenarios whose simulated P_G left a CED rating
  std::size_t droop_overloads = 0;
  std::size_t droop_losses = 0;
  std::size_t droop_inconclusive = 0;
  std::size_t theorem_3_1_mismatches = 0;
  // File scenarios outside the range (--allow-outside-range): reported, not judged.
  std::size_t outside_range = 0;
  std::string outside_range_note;
  RatingStatus rating_status = RatingStatus::NotBounded;
  double rating_excess = 0.0;
  std::vector<RatingNeed> rating_needed;  // every inverter outside its rating, in bus order
  std::optional<WorstLoading> worst_ced_loading;    // over the verified scenarios
  std::optional<WorstLoading> worst_droop_loading;
  std::vector<std::string> reasons;
  // Lines with G > 0: the guarantees are for the lossless model (lossyRunNote); empty when lossless.
  std::string lossy_note;

  bool operator==(const VerdictSummary&) const = default;
};

// What a run on a network with lossy lines means (docs/limits.md): the theorems are for the
// lossless model; the simulation is evidence on the lossy one, judged at both ends per limit_at.
[[nodiscard]] std::string lossyRunNote();
// Every inverter whose worst-case duty bound leaves its rating, in bus order.
[[nodiscard]] std::vector<RatingNeed> ratingNeeds(const Network& network, const DutyBounds& duties);

[[nodiscard]] VerdictSummary summarizeVerdict(const Network& network, const MainJob& job);

// The JSON `verdict` object, and back (missing fields of an older report read as defaults).
[[nodiscard]] nlohmann::ordered_json verdictJson(const VerdictSummary& verdict);
[[nodiscard]] VerdictSummary verdictFromJson(const nlohmann::ordered_json& verdict);

// The summary's sentences: what held, what plain droop did, the rating, in that order.
[[nodiscard]] std::string heldSentence(const VerdictSummary& verdict);
[[nodiscard]] std::string droopSentence(const VerdictSummary& verdict);
[[nodiscard]] std::string ratingSentence(const VerdictSummary& verdict);
[[nodiscard]] std::string ratingText(RatingStatus status, double excess, const std::vector<RatingNeed>& needs,
                                     bool design_valid);
// `cedplan design`'s one line on stderr: the design and what the worst case says of its ratings.
[[nodiscard]] std::string ratedDesignSummary(const Network& network, const RatedDesign& rated);

}  // namespace cedplan
