// The audit's per-line table as CSV, written from the JSON so that the two always agree.
#include <sstream>

#include "cedplan/report/audit_report.hpp"
#include "cedplan/report/svg_writer.hpp"

namespace cedplan {

namespace {

using json = nlohmann::ordered_json;

// Numbers as JSON writes them (shortest round trip), "inf" strings as they are, null empty.
std::string cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.dump();
}

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string auditCsv(const json& report) {
  std::ostringstream out;
  out << "rank,id,from,to,pmax,ub,lb,bound,loading,witness,witness_loading,gap,dc_max,dc_min,needs_ced,"
         "n1_worst_loading,n1_worst_outage\n";
  for (const json& l : report.at("lines")) {
    const json& w = l.at("witness");
    const json& dc = l.at("dc");
    const json n1 = l.contains("n1") ? l.at("n1") : json(nullptr);
    out << cell(l.at("rank")) << ',' << quoted(cell(l.at("id"))) << ',' << quoted(cell(l.at("from"))) << ','
        << quoted(cell(l.at("to"))) << ',' << cell(l.at("pmax")) << ',' << cell(l.at("ub")) << ',' << cell(l.at("lb"))
        << ',' << cell(l.at("bound")) << ',' << cell(l.at("loading")) << ','
        << (w.is_null() ? "" : cell(w.at("abs_flow"))) << ',' << (w.is_null() ? "" : cell(w.at("loading"))) << ','
        << (w.is_null() ? "" : cell(w.at("gap"))) << ',' << (dc.is_null() ? "" : cell(dc.at("max"))) << ','
        << (dc.is_null() ? "" : cell(dc.at("min"))) << ',' << cell(l.at("needs_ced")) << ','
        << (n1.is_null() ? "" : cell(n1.at("worst_loading"))) << ','
        << (n1.is_null() ? "" : quoted(cell(n1.at("outage")))) << '\n';
  }
  return out.str();
}

}  // namespace cedplan
