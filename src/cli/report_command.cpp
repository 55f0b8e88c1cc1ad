// `cedplan report REPORT.json -o REPORT.html`, and the HTML file of `cedplan run --html`.
#include <fstream>
#include <iostream>
#include <sstream>

#include "cedplan/io/bounded_read.hpp"
#include "cedplan/report/html_report.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/report/run_report_check.hpp"
#include "cli_support.hpp"
#include "commands.hpp"

namespace cedplan::cli {

namespace {

nlohmann::ordered_json readRunReport(const std::string& path, const InputLimits& limits) {
  const BoundedRead read = readFileBounded(path, limits.max_bytes);
  if (!read.text) throw UsageError(path + ": " + read.problem);
  nlohmann::ordered_json document;
  try {
    document = nlohmann::ordered_json::parse(*read.text);
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number beyond a double (1e400)
    throw UsageError(path + ": not a JSON document (" + e.what() + ")");
  }
  if (const auto problem = notARunReport(document))
    throw UsageError(path + ": not a `cedplan run` report: " + *problem +
                     "; make one with `cedplan run NET --series -o REPORT.json`");
  if (const auto problem = runReportInconsistency(document))
    throw UsageError(path + ": an inconsistent `cedplan run` report: " + *problem +
                     "; it was changed after cedplan wrote it: run `cedplan run` again");
  return document;
}

void writeHtml(const std::string& html, const std::optional<std::string>& output) {
  if (output) {
    writeFileAtomically(*output, html);
  } else {
    writeStdout(html);
  }
}

}  // namespace

void writeRunHtml(const nlohmann::ordered_json& run_report, const std::string& path) {
  writeFileAtomically(path, htmlReport(run_report));
}

void stripSeries(nlohmann::ordered_json& run_report) {
  if (!run_report.contains("scenarios") || !run_report["scenarios"].is_array()) return;
  for (auto& scenario : run_report["scenarios"])
    for (const char* control : {"ced", "droop"})
      if (scenario.contains(control) && scenario[control].is_object()) scenario[control].erase("series");
}

int runReportCommand(const GlobalOptions& global, const ReportCommand& options) {
  if (options.output) refuseSameFile("-o", *options.output, "the report", options.input);
  const nlohmann::ordered_json report = readRunReport(options.input, global.limits);
  if (!runReportHasSeries(report))
    std::cerr << "cedplan report: " << options.input
              << " has no time series: the HTML has no plots (rerun `cedplan run NET --series` or `--html`)\n";
  writeHtml(htmlReport(report), options.output);
  return kDone;
}

}  // namespace cedplan::cli
