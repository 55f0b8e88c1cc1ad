#pragma once
// The documents of `cedplan audit` (docs/audit.md): the JSON (schemas/audit.schema.json), the
// per-line CSV (the same numbers as the JSON's `lines`), the summary lines for stderr and the
// HTML page (ranked table, network diagram coloured by worst-case loading).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/audit.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

[[nodiscard]] nlohmann::ordered_json auditReport(const Network& network, const NetworkAudit& audit);

// One row per line in rank order; header: rank,id,from,to,pmax,ub,lb,bound,loading,witness,
// witness_loading,gap,dc_max,dc_min,needs_ced,n1_worst_loading,n1_worst_outage.
[[nodiscard]] std::string auditCsv(const nlohmann::ordered_json& audit_report);

[[nodiscard]] std::vector<std::string> auditSummary(const nlohmann::ordered_json& audit_report);

[[nodiscard]] std::string auditHtml(const Network& network, const nlohmann::ordered_json& audit_report);

}  // namespace cedplan
