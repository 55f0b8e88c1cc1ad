// The audit's summary for stderr, from its JSON.
#include <sstream>

#include "cedplan/report/audit_report.hpp"
#include "cedplan/report/svg_writer.hpp"

namespace cedplan {

namespace {

using json = nlohmann::ordered_json;

std::string num(const json& v, int significant = 4) {
  if (v.is_string()) return v.get<std::string>();
  return formatSignificant(v.get<double>(), significant);
}

std::string idList(const json& ids, std::size_t most) {
  std::string out;
  std::size_t i = 0;
  for (const json& id : ids) {
    if (i == most) return out + ", ... (" + std::to_string(ids.size()) + " in all)";
    if (i++ > 0) out += ", ";
    out += id.get<std::string>();
  }
  return out;
}

}  // namespace

std::vector<std::string> auditSummary(const json& r) {
  std::vector<std::string> out;
  out.push_back("cedplan audit: " + r.at("network").get<std::string>() + " (" + std::to_string(r.at("lines").size()) +
                " lines, " + r.at("method").get<std::string>() + " bounds)");
  if (r.at("bounds_status") != "ok") out.push_back("  bounds: " + r.at("bounds_status").get<std::string>());
  std::size_t shown = 0;
  for (const json& l : r.at("lines")) {
    if (shown++ == 3) break;
    std::string line = "  #" + std::to_string(l.at("rank").get<std::size_t>()) + " " + l.at("id").get<std::string>() +
                       ": worst |P|/pmax <= " + num(l.at("loading")) + " (bound " + num(l.at("bound")) + " p.u.)";
    if (!l.at("witness").is_null())
      line += ", reached " + num(l.at("witness").at("loading")) + " at an equilibrium (witness " +
              num(l.at("witness").at("abs_flow")) + " p.u.)";
    out.push_back(line);
  }
  const json& ced = r.at("ced_lines");
  out.push_back("  lines that would need CED (bound > pmax): " + (ced.empty() ? std::string("none") : std::to_string(ced.size()) + " (" + idList(ced, 8) + ")"));
  const json& load = r.at("loadability");
  if (load.at("available").get<bool>()) {
    std::string line = "  whole-range loadability (Theorem 3.1): lambda* = " + num(load.at("lambda"));
    if (!load.at("exact").get<bool>()) line += " (bounds [" + num(load.at("lambda_lower")) + ", " + num(load.at("lambda")) + "])";
    else line += " (exact)";
    if (!load.at("critical_cut").is_null()) line += " across " + idList(load.at("critical_cut").at("lines"), 6);
    out.push_back(line);
  }
  const json& sync = r.at("synchronization");
  if (sync.at("available").get<bool>()) {
    const json& dcb = sync.at("dcb");
    const json& cut = sync.at("cutset");
    out.push_back(std::string("  DCB") + (dcb.at("approximate").get<bool>() ? " (approximate)" : " (exact on this tree)") +
                  ": max ||B'L+a|| = " + num(dcb.at("value")) + ", margin " + num(dcb.at("margin")) +
                  "; cutset test (sufficient): " + (cut.at("pass").get<bool>() ? "pass" : "fail") + ", margin " +
                  num(cut.at("margin")) + " (threshold " + num(cut.at("threshold")) + ", ||P|| = " + num(cut.at("projection_norm")) + ")");
  }
  const json& n1 = r.at("contingencies");
  if (n1.at("mode") == "n-1") {
    std::string line = "  N-1 (" + n1.at("method").get<std::string>() + "): " + std::to_string(n1.at("count").get<std::size_t>()) +
                       " contingencies, " + std::to_string(n1.at("islanding_count").get<std::size_t>()) + " islanding";
    for (const json& c : n1.at("cases")) {
      if (c.at("islanding").get<bool>()) continue;
      line += "; smallest margin " + num(c.at("margin")) + " with " + c.at("outage").get<std::string>() + " out (" +
              (c.at("worst_line").is_null() ? std::string("-") : c.at("worst_line").get<std::string>()) + " at " +
              num(c.at("worst_loading")) + " of pmax)";
      break;
    }
    if (n1.at("interrupted").get<bool>()) line += " [interrupted]";
    out.push_back(line);
  }
  return out;
}

}  // namespace cedplan
