#include "cedplan/report/audit_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cedplan/report/json_report.hpp"

namespace cedplan {

namespace {

using json = nlohmann::ordered_json;

json cutJson(const Network& network, const std::optional<CriticalCut>& cut) {
  if (!cut) return nullptr;
  return {{"buses", busIdsJson(network, cut->buses)},
          {"lines", lineIdsJson(network, cut->lines)},
          {"imbalance", jsonNumber(cut->imbalance, "critical_cut.imbalance")},
          {"capacity", jsonNumber(cut->capacity, "critical_cut.capacity")}};
}

json loadabilityJson(const Network& network, const RangeLoadability& r, bool with_corner) {
  json doc;
  doc["available"] = r.available;
  if (!r.available) return doc;
  doc["lambda"] = jsonNumber(r.lambda, "lambda");
  doc["lambda_lower"] = jsonNumber(r.lambda_lower, "lambda_lower");
  doc["exact"] = r.exact;
  doc["method"] = toString(r.method);
  doc["synchronization_excluded"] = r.lambda < 1.0;
  doc["critical_cut"] = cutJson(network, r.critical_cut);
  if (with_corner) doc["corner"] = injectionsJson(r.corner);
  doc["cut_checks"] = r.cut_checks;
  return doc;
}

const char* loadabilityNote(const RangeLoadability& r) {
  switch (r.method) {
    case RangeLoadabilityMethod::InfiniteBus: return "exact: with an infinite bus the all-top and all-bottom corners decide every cut";
    case RangeLoadabilityMethod::Tree: return "exact: on a tree every cut that matters is one line";
    case RangeLoadabilityMethod::Enumeration: return "exact: every cut enumerated";
    case RangeLoadabilityMethod::Search: break;
  }
  return r.exact ? "exact: the search's value meets the DC-routing lower bound"
                 : "bounds: lambda is attained at the corner (an upper bound of the minimum); lambda_lower = 1 / DCB value "
                   "(the DC flows route every point's injections) is a rigorous lower bound";
}

}  // namespace

json auditReport(const Network& network, const NetworkAudit& audit) {
  json doc;
  doc["command"] = "audit";
  doc["network"] = network.name();
  doc["method"] = toString(audit.method);
  doc["bounds_status"] = toString(audit.bounds.status);
  if (!audit.bounds.message.empty()) doc["bounds_message"] = audit.bounds.message;
  json buses = json::array();
  for (const Bus& b : network.buses()) buses.push_back(b.id);
  doc["buses"] = std::move(buses);

  // Per line the N-1 worst loading and the outage causing it.
  std::vector<double> n1_worst(network.numLines(), -1.0);
  std::vector<std::optional<LineIndex>> n1_outage(network.numLines());
  for (const ContingencyAudit& c : audit.contingencies)
    for (std::size_t l = 0; l < network.numLines(); ++l)
      if (std::isfinite(c.loading[l]) && c.loading[l] > n1_worst[l]) n1_worst[l] = c.loading[l], n1_outage[l] = c.outage;

  json lines = json::array();
  for (std::size_t r = 0; r < audit.ranking.size(); ++r) {
    const LineAudit& row = audit.lines[audit.ranking[r]];
    const Line& line = network.line(row.line);
    json j;
    j["rank"] = r + 1;
    j["id"] = line.id;
    j["from"] = network.bus(line.from).id;
    j["to"] = network.bus(line.to).id;
    j["pmax"] = jsonNumber(line.pmax, "pmax");
    j["capacity"] = jsonNumber(network.capacity(row.line), "capacity");
    j["ub"] = jsonNumber(row.ub, "ub");
    j["lb"] = jsonNumber(row.lb, "lb");
    j["bound"] = jsonNumber(row.bound, "bound");
    j["loading"] = jsonNumber(row.loading, "loading");
    j["direction"] = row.sense > 0 ? "from_to" : "to_from";
    j["needs_ced"] = row.needs_ced;
    j["corner"] = row.corner ? injectionsJson(*row.corner) : json(nullptr);
    if (row.witness) {
      j["witness"] = {{"flow", jsonNumber(row.witness_flow, "witness.flow")},
                      {"abs_flow", jsonNumber(*row.witness, "witness.abs_flow")},
                      {"loading", jsonNumber(*row.witness / line.pmax, "witness.loading")},
                      {"gap", jsonNumber(row.bound - *row.witness, "witness.gap")},
                      {"source", row.witness_source},
                      {"point", injectionsJson(row.witness_point)}};
    } else {
      j["witness"] = nullptr;
    }
    if (audit.dc_feasible)
      j["dc"] = {{"max", jsonNumber(row.dc_max, "dc.max")},
                 {"min", jsonNumber(row.dc_min, "dc.min")},
                 {"loading", jsonNumber(std::max(row.dc_max, -row.dc_min) / line.pmax, "dc.loading")}};
    else
      j["dc"] = nullptr;
    if (audit.contingency_mode == ContingencyMode::N1)
      j["n1"] = n1_outage[row.line.value()]
                    ? json{{"worst_loading", jsonNumber(n1_worst[row.line.value()], "n1.worst_loading")},
                           {"outage", network.line(*n1_outage[row.line.value()]).id}}
                    : json(nullptr);
    lines.push_back(std::move(j));
  }
  doc["lines"] = std::move(lines);
  doc["ced_lines"] = lineIdsJson(network, audit.ced_lines);

  json load = loadabilityJson(network, audit.loadability, true);
  if (audit.loadability.available) load["note"] = loadabilityNote(audit.loadability);
  doc["loadability"] = std::move(load);

  const SyncConditions& s = audit.sync;
  json sync;
  sync["available"] = s.available;
  if (s.available) {
    sync["dcb"] = {{"value", jsonNumber(s.dcb_value, "dcb.value")},
                   {"margin", jsonNumber(s.dcbMargin(), "dcb.margin")},
                   {"pass", s.dcbPass()},
                   {"approximate", !network.isRadial()},
                   {"line", network.line(s.dcb_line).id},
                   {"corner", injectionsJson(s.dcb_corner)}};
    sync["cutset"] = {{"projection_norm", jsonNumber(s.projection_norm, "cutset.projection_norm")},
                      {"threshold", jsonNumber(s.cutset_threshold, "cutset.threshold")},
                      {"alpha", jsonNumber(s.cutset_alpha, "cutset.alpha")},
                      {"gamma", jsonNumber(s.cutset_gamma, "cutset.gamma")},
                      {"value", jsonNumber(s.dcb_value, "cutset.value")},
                      {"margin", jsonNumber(s.cutsetMargin(), "cutset.margin")},
                      {"pass", s.cutsetPass()}};
  }
  doc["synchronization"] = std::move(sync);

  json n1;
  n1["mode"] = toString(audit.contingency_mode);
  if (audit.contingency_mode == ContingencyMode::N1) {
    n1["method"] = toString(audit.contingency_method);
    n1["interrupted"] = audit.interrupted;
    std::size_t islanding = 0;
    json cases = json::array();
    for (const ContingencyAudit& c : audit.contingencies) {
      json j;
      j["outage"] = network.line(c.outage).id;
      j["islanding"] = c.islanding;
      if (c.islanding) {
        ++islanding;
        json islands = json::array();
        for (const std::vector<BusIndex>& part : c.islands) islands.push_back(busIdsJson(network, part));
        j["islands"] = std::move(islands);
      } else {
        j["status"] = toString(c.status);
        j["margin"] = jsonNumber(c.margin(), "margin");
        j["worst_line"] = c.worst_line ? json(network.line(*c.worst_line).id) : json(nullptr);
        j["worst_loading"] = jsonNumber(c.worst_loading, "worst_loading");
        j["overloaded"] = lineIdsJson(network, c.overloaded);
        j["loadability"] = loadabilityJson(network, c.loadability, false);
        j["dcb_value"] = jsonNumber(c.dcb_value, "dcb_value");
      }
      cases.push_back(std::move(j));
    }
    n1["count"] = audit.contingencies.size();
    n1["islanding_count"] = islanding;
    n1["cases"] = std::move(cases);
  }
  doc["contingencies"] = std::move(n1);
  doc["interrupted"] = audit.interrupted;
  if (!network.isLossless())
    doc["lossy_note"] = "some lines have a conductance G > 0: the audit is of the lossless model";
  return doc;
}

}  // namespace cedplan
