#include "cedplan/report/json_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>
#include <unistd.h>

#include "cedplan/report/outcome_text.hpp"

namespace cedplan {

using json = nlohmann::ordered_json;

json jsonNumber(double value, const char* what) {
  if (std::isnan(value)) throw NumericalError(std::string("non-finite value (NaN) computed for ") + what);
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}

json lineIdsJson(const Network& network, const KeyLineSet& set) {
  json ids = json::array();
  for (const LineIndex l : set.lines()) ids.push_back(network.line(l).id);
  return ids;
}

json lineIdsJson(const Network& network, const std::vector<LineIndex>& lines) {
  json ids = json::array();
  for (const LineIndex l : lines) ids.push_back(network.line(l).id);
  return ids;
}

json injectionsJson(const Injections& x) {
  json pref = json::array(), pload = json::array();
  for (std::size_t k = 0; k < x.pref.size(); ++k) {
    pref.push_back(jsonNumber(x.pref[k], "pref"));
    pload.push_back(jsonNumber(x.pload[k], "pload"));
  }
  return {{"pref", std::move(pref)}, {"pload", std::move(pload)}};
}

json busIdsJson(const Network& network, const std::vector<BusIndex>& buses) {
  json ids = json::array();
  for (const BusIndex b : buses) ids.push_back(network.bus(b).id);
  return ids;
}

namespace {

json setsJson(const Network& network, const std::vector<KeyLineSet>& sets) {
  json out = json::array();
  for (const KeyLineSet& s : sets) out.push_back(lineIdsJson(network, s));
  return out;
}

}  // namespace

json boundsReport(const Network& network, const KeyLineSet& key, BoundMethod method, const FlowBounds& bounds) {
  json doc;
  doc["command"] = "bounds";
  doc["network"] = network.name();
  doc["method"] = toString(method);
  doc["key_lines"] = lineIdsJson(network, key);
  doc["status"] = toString(bounds.status);
  if (bounds.status == BoundsStatus::UnboundedCycle) {
    doc["cycle"] = lineIdsJson(network, bounds.cycle);
    doc["hint"] = std::string(kUnboundedCycleHint);
  }
  if (!bounds.message.empty()) doc["message"] = bounds.message;
  doc["satisficing"] = bounds.satisficing;
  json lines = json::array();
  for (std::size_t i = 0; i < bounds.lines.size(); ++i) {
    const LineIndex l{i};
    const Line& line = network.line(l);
    const LineFlowBounds& b = bounds.lines[i];
    json row = {{"id", line.id}, {"from", network.bus(line.from).id}, {"to", network.bus(line.to).id},
                {"key", key.contains(l)}};
    if (b.has_sourcing_sinking) {  // Procedure 5.1's four bounds; the LP has no such split
      row["ub_sourcing"] = jsonNumber(b.ub_sourcing, "ub_sourcing");
      row["ub_sinking"] = jsonNumber(b.ub_sinking, "ub_sinking");
      row["lb_sourcing"] = jsonNumber(b.lb_sourcing, "lb_sourcing");
      row["lb_sinking"] = jsonNumber(b.lb_sinking, "lb_sinking");
    }
    row["ub"] = jsonNumber(b.ub, "ub");
    row["lb"] = jsonNumber(b.lb, "lb");
    row["pmax"] = jsonNumber(line.pmax, "pmax");
    row["ok"] = b.ok;
    lines.push_back(std::move(row));
  }
  doc["lines"] = std::move(lines);
  return doc;
}

json searchReport(const Network& network, const SearchOptions& options, const SearchResult& result) {
  json doc;
  doc["command"] = "search";
  doc["network"] = network.name();
  doc["mode"] = toString(options.mode);
  doc["method"] = toString(options.bounds.method);
  if (options.deployable) doc["deployable"] = true;
  doc["complete"] = result.complete();
  doc["stopped_by"] = toString(result.summary.stopped_by);
  if (result.interrupted()) doc["interrupted"] = true;
  doc["tested"] = result.tested();
  const std::vector<KeyLineSet> satisficing = result.satisficing();
  doc["satisficing_count"] = satisficing.size();
  doc["satisficing"] = setsJson(network, satisficing);
  doc["irreducible"] = setsJson(network, result.irreducible());
  doc["minimal"] = setsJson(network, result.minimal());
  const auto optionalSize = [](const std::optional<std::size_t>& x) { return x ? json(*x) : json(nullptr); };
  doc["minimum_size"] = optionalSize(result.minimumSize());
  if (const SizeBounds* size = result.sizeBounds()) {
    doc["proven"] = size->proven;
    doc["lower_bound"] = optionalSize(size->lower_bound);
    doc["upper_bound"] = optionalSize(result.upperBound());
    doc["gap"] = optionalSize(result.gap());
    doc["forced"] = lineIdsJson(network, size->forced);
    if (options.deployable) {
      doc["needed_undeployable"] = lineIdsJson(network, result.summary.needed_undeployable);
      doc["needed_crowded"] = lineIdsJson(network, result.summary.needed_crowded);
    }
    json proofs = json::array();
    for (const IrreducibilityProof& p : result.proofs()) {
      json removals = json::array();
      for (const RemovalCheck& r : p.removals)
        removals.push_back({{"line", network.line(r.line).id}, {"satisficing", r.satisficing}});
      proofs.push_back({{"set", lineIdsJson(network, p.set)}, {"removals", std::move(removals)}});
    }
    doc["proofs"] = std::move(proofs);
  }
  doc["note"] = searchNote(options, result);
  return doc;
}

json cutsReport(const Network& network, const CutCheck& check) {
  json doc;
  doc["command"] = "cuts";
  doc["network"] = network.name();
  doc["delta_omega_com"] = jsonNumber(check.delta_omega_com, "delta_omega_com");
  doc["equilibrium_excluded"] = check.equilibrium_excluded;
  doc["loadability"] = jsonNumber(check.loadability, "loadability");
  doc["max_excess"] = jsonNumber(check.max_excess, "max_excess");
  if (check.critical_cut) {
    const CriticalCut& cut = *check.critical_cut;
    doc["critical_cut"] = {{"buses", busIdsJson(network, cut.buses)},
                           {"lines", lineIdsJson(network, cut.lines)},
                           {"imbalance", jsonNumber(cut.imbalance, "critical_cut.imbalance")},
                           {"capacity", jsonNumber(cut.capacity, "critical_cut.capacity")}};
  } else {
    doc["critical_cut"] = nullptr;
  }
  json injections = json::object();
  for (std::size_t b = 0; b < check.injections.size(); ++b)
    injections[network.bus(BusIndex{b}).id] = jsonNumber(check.injections[b], "injection");
  doc["injections"] = std::move(injections);
  doc["exact"] = check.exact;
  if (!network.isLossless())
    doc["lossy_note"] = "some lines have a conductance G > 0: Theorem 3.1 is proven for lossless networks, so the "
                        "cut check is not exact here and the loadability is that of the lossless model";
  return doc;
}

json dutyBoundJson(const Network& network, const InverterDuty& d) {
  const Bus& bus = network.bus(d.bus);
  const double slack = kDutyBoundSlack;
  return {{"bus", bus.id},
          {"pg_min", jsonNumber(bus.pg_min, "pg_min")},
          {"pg_max", jsonNumber(bus.pg_max, "pg_max")},
          {"duty_min", jsonNumber(d.sink.bound, "duty_min")},
          {"duty_max", jsonNumber(d.supply.bound, "duty_max")},
          {"proven", d.sink.proven && d.supply.proven},
          {"within_rating", d.supplyExcess(bus) <= slack && d.sinkExcess(bus) <= slack},
          {"excess", jsonNumber(d.supplyExcess(bus) + d.sinkExcess(bus), "excess")}};
}

json ratingReport(const Network& network, const DutyBounds& duties, const RatingAssessment& rating,
                  const std::vector<DesignAlternative>& alternatives, std::optional<std::size_t> chosen) {
  json inverters = json::array();
  for (const InverterDuty& d : duties.inverters) {
    json row = dutyBoundJson(network, d);
    row["control"] = d.ced_line ? "ced" : "droop";
    inverters.push_back(std::move(row));
  }
  json compared = json::array();
  for (const DesignAlternative& a : alternatives) {
    json ced = json::array();
    for (const CedAssignment& c : a.ced)
      ced.push_back({{"bus", network.bus(c.bus).id}, {"line", network.line(c.line).id},
                     {"placement", toString(c.placement)}});
    compared.push_back({{"key_lines", lineIdsJson(network, a.key)},
                        {"ced", std::move(ced)},
                        {"epsilon", jsonNumber(a.epsilon, "epsilon")},
                        {"rating_status", toString(a.rating.status)},
                        {"rating_excess", jsonNumber(a.rating.rating_excess, "rating_excess")},
                        {"ced_duty", jsonNumber(a.rating.ced_duty, "ced_duty")}});
  }
  json out = {{"status", toString(rating.status)},
              {"rating_excess", jsonNumber(rating.rating_excess, "rating_excess")},
              {"ced_duty", jsonNumber(rating.ced_duty, "ced_duty")},
              {"bound_status", toString(duties.status)},
              {"inverters", std::move(inverters)},
              {"alternatives", std::move(compared)},
              {"chosen", chosen ? json(*chosen) : json(nullptr)}};
  if (!duties.message.empty()) out["bound_message"] = duties.message;
  return out;
}

json remediesJson(const Network& network, const RemedySearch& search) {
  json list = json::array();
  for (const Remedy& r : search.remedies) {
    json row = {{"kind", toString(r.kind)}, {"alternative", r.alternative + 1}};
    if (r.bus) row["bus"] = network.bus(*r.bus).id;
    if (r.line) row["line"] = network.line(*r.line).id;
    switch (r.kind) {
      case RemedyKind::RateCedInverter:
      case RemedyKind::RateDroopInverter:
        row["pg_min"] = jsonNumber(r.pg_min, "pg_min");
        row["pg_max"] = jsonNumber(r.pg_max, "pg_max");
        row["duty_min"] = jsonNumber(r.duty_min, "duty_min");
        row["duty_max"] = jsonNumber(r.duty_max, "duty_max");
        break;
      case RemedyKind::AddCedInverter:
        row["pg_min"] = jsonNumber(r.pg_min, "pg_min");
        row["pg_max"] = jsonNumber(r.pg_max, "pg_max");
        row["droop_gain"] = jsonNumber(r.droop_gain, "droop_gain");
        row["enforces_line"] = r.enforces_line;
        break;
      case RemedyKind::UprateLine:
        row["pmax"] = jsonNumber(r.pmax, "pmax");
        if (r.susceptance) row["B"] = jsonNumber(*r.susceptance, "B");
        break;
      case RemedyKind::NarrowRange:
        row["quantity"] = toString(r.quantity);
        row["limit"] = jsonNumber(r.limit, "limit");
        break;
      case RemedyKind::ChangePlacement: row["placement"] = toString(r.placement); break;
    }
    row["why"] = r.why;
    list.push_back(std::move(row));
  }
  return list;
}

std::vector<std::string> remedyLines(const json& remedies) {
  std::vector<std::string> out;
  if (!remedies.is_array()) return out;
  for (const json& r : remedies) {
    if (!r.is_object()) continue;
    const std::string alternative = r.contains("alternative") && r["alternative"].is_number_unsigned()
                                        ? std::to_string(r["alternative"].get<std::size_t>())
                                        : "?";
    out.push_back("[" + alternative + "] " + r.value("kind", std::string()) + ": " + r.value("why", std::string()));
  }
  return out;
}

json controlJson(const Network& network, const ControlConfiguration& control) {
  json out = json::array();
  for (const CedControl& c : control.ced) {
    if (c.law == CedLaw::SingleLine)
      out.push_back({{"bus", network.bus(c.bus).id},
                     {"law", toString(c.law)},
                     {"line", network.line(c.line).id},
                     {"gamma_max", jsonNumber(c.gamma_max, "gamma_max")},
                     {"epsilon", jsonNumber(c.epsilon, "epsilon")}});
    else
      out.push_back({{"bus", network.bus(c.bus).id},
                     {"law", toString(c.law)},
                     {"epsilon", jsonNumber(c.epsilon, "epsilon")},
                     {"C", jsonNumber(c.barrier_c, "C")}});
  }
  return out;
}

json ratedDesignReport(const Network& network, const DesignOptions& options, const RatedDesign& rated,
                       const RemedySearch& remedies) {
  json doc = designReport(network, options, rated.design);
  if (rated.design.valid) doc["control"] = controlJson(network, rated.control);  // the epsilon chosen by rating
  if (rated.design.valid)
    doc["rating"] = ratingReport(network, rated.duties, rated.rating, rated.alternatives, rated.chosen);
  doc["remedies"] = remediesJson(network, remedies);
  if (!remedies.note.empty()) doc["remedies_note"] = remedies.note;
  if (!remedies.complete) doc["remedies_complete"] = false;
  return doc;
}

json designReport(const Network& network, const DesignOptions& options, const Design& design) {
  json doc;
  doc["command"] = "design";
  doc["network"] = network.name();
  doc["valid"] = design.valid;
  if (!design.valid) doc["reason"] = designReason(network, design);
  doc["method"] = toString(options.bounds().method);
  if (options.bounds().method == BoundMethod::Lp || options.bounds().method == BoundMethod::Kvl) doc["capacity_rows"] = options.bounds().capacity_rows;
  doc["placement_policy"] = toString(options.placement);
  doc["key_lines"] = lineIdsJson(network, design.key);
  doc["key_source"] = toString(design.key_source);
  json ced = json::array();
  for (const CedDesign& d : design.ced) {
    ced.push_back({{"bus", network.bus(d.assignment.bus).id},
                   {"line", network.line(d.assignment.line).id},
                   {"placement", toString(d.assignment.placement)},
                   {"partner", network.bus(d.assignment.partner).id},
                   {"pmax", jsonNumber(network.line(d.assignment.line).pmax, "pmax")},
                   {"tau_max", jsonNumber(d.tension.tau_max, "tau_max")},
                   {"tau_min", jsonNumber(d.tension.tau_min, "tau_min")},
                   {"tau_eq144", {{"tau_max", jsonNumber(d.tension_sum.tau_max, "tau_max")},
                                  {"tau_min", jsonNumber(d.tension_sum.tau_min, "tau_min")}}},
                   {"gamma_max_required", jsonNumber(d.gamma_max_required, "gamma_max_required")},
                   {"gamma_max", jsonNumber(d.gamma_max, "gamma_max")},
                   {"epsilon", jsonNumber(d.epsilon, "epsilon")}});
  }
  for (std::size_t i = 0; i < design.ced.size(); ++i)
    if (design.ced[i].tension_exact)
      ced[i]["tau_exact"] = {{"tau_max", jsonNumber(design.ced[i].tension_exact->tau_max, "tau_max")},
                             {"tau_min", jsonNumber(design.ced[i].tension_exact->tau_min, "tau_min")}};
  doc["ced"] = std::move(ced);
  // The deployable configuration in the format `simulate/run --config` read (absent when invalid).
  if (design.valid) doc["control"] = controlJson(network, controlFromDesign(design));
  json droop = json::array();
  for (const BusIndex b : design.droop_buses) droop.push_back(network.bus(b).id);
  doc["droop_buses"] = std::move(droop);
  json checks = json::array();
  for (const DesignCheck& c : design.checks)
    checks.push_back({{"name", toString(c.id)}, {"pass", c.pass}, {"detail", checkDetail(network, design, c)}});
  doc["checks"] = std::move(checks);
  doc["gamma_margin"] = jsonNumber(design.gamma_margin, "gamma_margin");
  if (design.bounds.status == BoundsStatus::Ok)
    doc["bounds"] = boundsReport(network, design.key, options.bounds().method, design.bounds)["lines"];
  else if (!design.bounds.message.empty())
    doc["bounds_message"] = design.bounds.message;
  if (design.search) {
    doc["search"] = {{"mode", toString(options.search.mode)},
                     {"proven", design.search->proven()},
                     {"complete", design.search->complete()},
                     {"stopped_by", toString(design.search->summary.stopped_by)},
                     {"tested", design.search->tested()},
                     {"satisficing_count", design.search->satisficing().size()},
                     {"minimal", setsJson(network, design.search->minimal())}};
    doc["search"]["note"] = designSearchNote(options, design);
  }
  return doc;
}

std::string toJsonText(const json& document) { return document.dump(2) + "\n"; }

}  // namespace cedplan
