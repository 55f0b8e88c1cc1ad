#pragma once
// JSON documents of SPEC §11. Infinite numbers become "inf"/"-inf"; a NaN anywhere is a
// NumericalError (never written as null). Bus and line ids are strings; sets of lines are
// arrays of line ids in input order.
#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/rated_design.hpp"
#include "cedplan/analysis/remedies.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/report/output_file.hpp"  // writeFileAtomically, for the writers of these documents

namespace cedplan {

class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A finite number as itself, +-inf as "inf"/"-inf"; NaN throws NumericalError naming `what`.
// What to do when Procedure 5.1 meets a cycle without a key line (bounds JSON "hint", issue 11).
inline constexpr const char* kUnboundedCycleHint =
    "Procedure 5.1 (faithful, tightened) needs a key line on every cycle: key a line of this cycle "
    "(--key), or use --method kvl (the default of design and run), which keeps the angle law round "
    "every cycle, or lp, which bounds loop flows by the lines' capacity rows only";

[[nodiscard]] nlohmann::ordered_json jsonNumber(double value, const char* what);

[[nodiscard]] nlohmann::ordered_json lineIdsJson(const Network& network, const KeyLineSet& set);
[[nodiscard]] nlohmann::ordered_json lineIdsJson(const Network& network, const std::vector<LineIndex>& lines);
// A range point: {pref: [...], pload: [...]}, one value per bus in bus order.
[[nodiscard]] nlohmann::ordered_json injectionsJson(const Injections& inputs);
[[nodiscard]] nlohmann::ordered_json busIdsJson(const Network& network, const std::vector<BusIndex>& buses);

[[nodiscard]] nlohmann::ordered_json boundsReport(const Network& network, const KeyLineSet& key,
                                          BoundMethod method, const FlowBounds& bounds);
[[nodiscard]] nlohmann::ordered_json searchReport(const Network& network, const SearchOptions& options,
                                          const SearchResult& result);
[[nodiscard]] nlohmann::ordered_json cutsReport(const Network& network, const CutCheck& check);
[[nodiscard]] nlohmann::ordered_json designReport(const Network& network, const DesignOptions& options,
                                          const Design& design);
// A configuration as the `control` list of schemas/configuration.schema.json (what `design -o`
// writes and `simulate/run --config` read): {bus, law: single_line, line, gamma_max, epsilon}
// or {bus, law: all_incident, epsilon, C}.
[[nodiscard]] nlohmann::ordered_json controlJson(const Network& network, const ControlConfiguration& control);

// Pretty-printed with a final newline; numbers round-trip (shortest representation).
// One inverter's worst-case duty (analysis/duty_bounds.hpp) against its rating.
[[nodiscard]] nlohmann::ordered_json dutyBoundJson(const Network& network, const InverterDuty& duty);
// The design's `rating` block (issue 11 items 5, 6): what the worst-case duty bound says of the
// chosen configuration, per inverter, and every alternative designByWorstCase compared.
[[nodiscard]] nlohmann::ordered_json ratingReport(const Network& network, const DutyBounds& duties,
                                                  const RatingAssessment& rating,
                                                  const std::vector<DesignAlternative>& alternatives,
                                                  std::optional<std::size_t> chosen);
// The `remedies` array (issue 11 item 7): per remedy its kind, the alternative it belongs to (the
// remedies of one alternative go together), the fields of its kind and `why`.
[[nodiscard]] nlohmann::ordered_json remediesJson(const Network& network, const RemedySearch& remedies);
// One line per remedy for the summaries: "[1] rate_ced_inverter: why".
[[nodiscard]] std::vector<std::string> remedyLines(const nlohmann::ordered_json& remedies);
// designReport of the chosen design with its `rating` block and its `remedies`.
[[nodiscard]] nlohmann::ordered_json ratedDesignReport(const Network& network, const DesignOptions& options,
                                                       const RatedDesign& rated, const RemedySearch& remedies);

[[nodiscard]] std::string toJsonText(const nlohmann::ordered_json& document);

}  // namespace cedplan
