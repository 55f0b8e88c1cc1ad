// The audit's HTML page: summary, the network diagram coloured by worst-case loading (critical
// cut of the whole-range λ* shaded), the ranked line table and the N-1 table. Self-contained.
#include <algorithm>

#include "cedplan/report/audit_report.hpp"
#include "cedplan/report/network_diagram.hpp"
#include "cedplan/report/svg_writer.hpp"
#include "report/html_style.hpp"

namespace cedplan {

namespace {

using json = nlohmann::ordered_json;

std::string esc(const std::string& s) { return escapeXml(s); }
std::string num(const json& v) {
  if (v.is_null()) return "–";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  return formatSignificant(v.get<double>(), 4);
}

NetworkDiagramSpec diagramOf(const Network& network, const json& report) {
  NetworkDiagramSpec spec;
  spec.id = "audit-diagram";
  spec.title = "Network " + network.name() + ": lines coloured by worst-case |P|/pmax (rigorous bound)";
  for (const Bus& b : network.buses()) {
    DiagramBus d{};
    d.id = b.id;
    d.kind = diagramBusKind(std::string(toString(b.kind)), b.pg_min, b.pl_max);
    spec.buses.push_back(std::move(d));
  }
  for (const json& l : report.at("lines")) {
    DiagramLine d{};
    d.id = l.at("id").get<std::string>();
    d.from = l.at("from").get<std::string>();
    d.to = l.at("to").get<std::string>();
    d.pmax = l.at("pmax").get<double>();
    d.ub = l.at("ub").is_number() ? std::optional<double>(l.at("ub").get<double>()) : std::nullopt;
    d.lb = l.at("lb").is_number() ? std::optional<double>(l.at("lb").get<double>()) : std::nullopt;
    d.bounds_ok = !l.at("needs_ced").get<bool>();
    if (l.at("loading").is_number()) d.loading = l.at("loading").get<double>();
    spec.lines.push_back(std::move(d));
  }
  const json& load = report.at("loadability");
  if (load.at("available").get<bool>() && !load.at("critical_cut").is_null()) {
    DiagramCut cut;
    for (const json& b : load.at("critical_cut").at("buses")) cut.buses.push_back(b.get<std::string>());
    for (const json& l : load.at("critical_cut").at("lines")) cut.lines.push_back(l.get<std::string>());
    cut.caption = "critical cut of the whole-range loadability";
    spec.cut = std::move(cut);
  }
  spec.label_lines = network.numLines() <= 40;
  spec.height = std::clamp(440.0 + 14.0 * (static_cast<double>(network.numBuses()) - 12.0), 440.0, 900.0);
  return spec;
}

std::string lineTable(const json& report) {
  std::string out = "<section id=\"lines\">\n<h2>Lines ranked by worst-case loading</h2>\n"
                    "<p class=\"sub\">bound: the rigorous worst case over the whole range (" +
                    esc(report.at("method").get<std::string>()) +
                    "); witness: the largest |P| found at a plain-droop equilibrium of a range point (a lower bound "
                    "of the worst case); dc: the exact DC worst case (a screen).</p>\n<table class=\"data\">\n<thead><tr>"
                    "<th>#</th><th>line</th><th>pmax</th><th>bound</th><th>bound/pmax</th><th>witness</th>"
                    "<th>witness/pmax</th><th>dc/pmax</th><th>needs CED</th>";
  const bool n1 = report.at("contingencies").at("mode") == "n-1";
  if (n1) out += "<th>N-1 worst /pmax</th><th>with out</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const json& l : report.at("lines")) {
    const json& w = l.at("witness");
    const double loading = l.at("loading").is_number() ? l.at("loading").get<double>() : 1.0;
    out += "<tr data-line=\"" + esc(l.at("id").get<std::string>()) + "\"><td>" + num(l.at("rank")) + "</td><td>" +
           esc(l.at("id").get<std::string>()) + "</td><td>" + num(l.at("pmax")) + "</td><td>" + num(l.at("bound")) +
           "</td><td style=\"color:" + loadingColor(loading) + "\">" + num(l.at("loading")) + "</td><td>" +
           (w.is_null() ? "–" : num(w.at("abs_flow"))) + "</td><td>" + (w.is_null() ? "–" : num(w.at("loading"))) +
           "</td><td>" + (l.at("dc").is_null() ? "–" : num(l.at("dc").at("loading"))) + "</td><td>" +
           num(l.at("needs_ced")) + "</td>";
    if (n1) {
      const json& c = l.at("n1");
      out += "<td>" + (c.is_null() ? std::string("–") : num(c.at("worst_loading"))) + "</td><td>" +
             (c.is_null() ? std::string("–") : esc(c.at("outage").get<std::string>())) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n</section>\n";
}

std::string contingencyTable(const json& report) {
  const json& n1 = report.at("contingencies");
  if (n1.at("mode") != "n-1") return "";
  std::string out = "<section id=\"contingencies\">\n<h2>N-1: each line out, smallest margin first</h2>\n"
                    "<p class=\"sub\">margin = 1 − the largest bound/pmax (" +
                    esc(n1.at("method").get<std::string>()) +
                    " bounds); λ*: the whole-range loadability without the line.</p>\n<table class=\"data\">\n<thead><tr>"
                    "<th>line out</th><th>margin</th><th>worst line</th><th>overloaded</th><th>λ*</th><th>islands</th>"
                    "</tr></thead>\n<tbody>\n";
  for (const json& c : n1.at("cases")) {
    out += "<tr><td>" + esc(c.at("outage").get<std::string>()) + "</td>";
    if (c.at("islanding").get<bool>()) {
      std::string islands;
      for (const json& part : c.at("islands")) {
        std::string ids;
        for (const json& b : part) {
          if (!ids.empty()) ids += ' ';
          ids += b.get<std::string>();
        }
        if (!islands.empty()) islands += " | ";
        islands += "{" + ids + "}";
      }
      out += "<td>islanding</td><td>–</td><td>–</td><td>–</td><td>" + esc(islands) + "</td></tr>\n";
      continue;
    }
    const json& load = c.at("loadability");
    out += "<td>" + num(c.at("margin")) + "</td><td>" + num(c.at("worst_line")) + "</td><td>" +
           std::to_string(c.at("overloaded").size()) + "</td><td>" +
           (load.at("available").get<bool>() ? num(load.at("lambda")) : std::string("–")) + "</td><td>–</td></tr>\n";
  }
  return out + "</tbody>\n</table>\n</section>\n";
}

}  // namespace

std::string auditHtml(const Network& network, const json& report) {
  const std::string name = report.at("network").get<std::string>();
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                    "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                    "<meta name=\"generator\" content=\"cedplan\">\n<title>cedplan audit: " +
                    esc(name) + "</title>\n<style>" + std::string(html::styleSheet()) + "</style>\n</head>\n<body>\n<main>\n";
  out += "<h1>cedplan audit: " + esc(name) + "</h1>\n<section id=\"summary\">\n<h2>Margins</h2>\n<ul>\n";
  for (const std::string& line : auditSummary(report)) {
    const std::size_t first = line.find_first_not_of(' ');
    out += "<li>" + esc(line.substr(first == std::string::npos ? 0 : first)) + "</li>\n";
  }
  out += "</ul>\n</section>\n";
  out += "<section id=\"diagram\">\n<h2>Network</h2>\n<p class=\"sub\">Line colour: worst-case |P|/pmax below 0.5 "
         "<span style=\"color:#2e7d32\">green</span>, below 0.8 <span style=\"color:#f9a825\">amber</span>, below 1 "
         "<span style=\"color:#ef6c00\">orange</span>, from 1 <span style=\"color:#c62828\">red</span> (would need CED). "
         "The shaded side is the critical cut of the whole-range loadability.</p>\n" +
         networkDiagramSvg(diagramOf(network, report)) + "\n</section>\n";
  out += lineTable(report);
  out += contingencyTable(report);
  out += "</main>\n</body>\n</html>\n";
  return out;
}

}  // namespace cedplan
