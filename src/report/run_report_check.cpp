#include "cedplan/report/run_report_check.hpp"

#include <cstddef>
#include <vector>

namespace cedplan {

namespace {

using Json = nlohmann::ordered_json;

const Json& member(const Json& object, const char* key) {
  static const Json null_value;  // immutable: no state shared between calls
  return object.is_object() && object.contains(key) ? object[key] : null_value;
}

bool isTrue(const Json& value) { return value.is_boolean() && value.get<bool>(); }

// cedHolds() of simulation/verification.hpp, from the scenario's "ced" document: the run in
// full (its lines' `violated`) or its summary (`violated_lines`, run --detail summary).
bool cedHolds(const Json& ced) {
  if (member(ced, "status") != "ok" || !isTrue(member(ced, "synchronized"))) return false;
  if (!ced.contains("lines")) return member(ced, "violated_lines").is_array() && member(ced, "violated_lines").empty();
  for (const Json& line : member(ced, "lines"))
    if (!member(line, "violated").is_boolean() || isTrue(member(line, "violated"))) return false;
  return member(ced, "lines").is_array();
}

}  // namespace

std::optional<std::string> runReportInconsistency(const Json& report) {
  const Json& verdict = member(report, "verdict");
  const Json& scenarios = member(report, "scenarios");
  if (!verdict.is_object()) return "its \"verdict\" is not an object";
  // Scenarios outside the declared range (--allow-outside-range) are reported but not judged.
  std::vector<std::string> failed;
  std::size_t judged = 0;
  for (const Json& s : scenarios) {
    if (isTrue(member(s, "outside_range"))) continue;
    ++judged;
    if (!cedHolds(member(s, "ced"))) failed.push_back(member(s, "name").is_string() ? member(s, "name").get<std::string>() : "?");
  }
  const std::string held = std::to_string(judged - failed.size()) + " of " + std::to_string(judged) +
                           " scenarios inside the range held under CED";
  const Json& count = member(verdict, "scenarios");
  if (!count.is_number_unsigned() || count.get<std::size_t>() != scenarios.size())
    return "the verdict counts " + count.dump() + " scenarios, the report holds " + std::to_string(scenarios.size());
  const Json& outside = member(verdict, "outside_range");
  if (!outside.is_null() &&
      (!outside.is_number_unsigned() || outside.get<std::size_t>() != scenarios.size() - judged))
    return "the verdict counts " + outside.dump() + " scenarios outside the range, the report marks " +
           std::to_string(scenarios.size() - judged);
  const Json& failures = member(verdict, "ced_failures");
  if (!failures.is_number_unsigned() || failures.get<std::size_t>() != failed.size())
    return "the verdict counts " + failures.dump() + " CED failures, but " + held;
  const Json& status = member(verdict, "status");
  const bool says_valid = status == "valid" || isTrue(member(verdict, "valid"));
  if (says_valid != (status == "valid" && isTrue(member(verdict, "valid"))))
    return "the verdict's \"status\" and \"valid\" disagree";
  if (says_valid && !failed.empty())
    return "the verdict says valid, but " + held + " (first failure: scenario " + failed.front() + ")";
  if (says_valid && !isTrue(member(member(report, "design"), "valid")))
    return "the verdict says valid, but the design is not valid";
  if (says_valid && member(report, "problems").is_array() && !member(report, "problems").empty())
    return "the verdict says valid, but the verification had problems";
  for (const Json& ced : member(report, "configuration"))
    if (says_valid && member(ced, "within_rating").is_boolean() && !isTrue(member(ced, "within_rating")))
      return "the verdict says valid, but a CED inverter needs a larger rating (verdict needs_larger_ced_rating)";
  if (says_valid && isTrue(member(report, "interrupted"))) return "the verdict says valid, but the run was interrupted";
  return std::nullopt;
}

}  // namespace cedplan
