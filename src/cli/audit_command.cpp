// `cedplan audit NET`: load, audit (analysis) with its witnesses (simulation), write the JSON,
// and with --csv / --html the table and the page; the summary on stderr.
#include <iostream>

#include "cedplan/analysis/audit.hpp"
#include "cedplan/report/audit_report.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/simulation/audit_witness.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "option_binding.hpp"
#include "progress_line.hpp"

namespace cedplan::cli {

int runAudit(const GlobalOptions& global, const AuditCommand& command) {
  refuseReportClashes(command.io, command.html, command.csv);
  const Network network = loadInputNetwork(global, command.io.network);
  AuditOptions options = command.audit;
  throwOnProblems(optionProblems(options));
  for (const std::string& problem : auditOptionProblems(options)) throw UsageError(problem);

  const InterruptScope interrupts;
  ProgressLine progress(progressWanted(global.quiet));
  options.progress = Progress(progress);
  NetworkAudit audit = auditNetwork(network, options);
  if (!command.no_witness) addWitnesses(network, audit, WitnessOptions{options.threads});
  progress.finish();

  const nlohmann::ordered_json report = auditReport(network, audit);
  if (command.csv) writeFileAtomically(*command.csv, auditCsv(report));
  if (command.html) writeFileAtomically(*command.html, auditHtml(network, report));
  emit(report, command.io.output);
  for (const std::string& line : auditSummary(report)) std::cerr << line << "\n";
  if (audit.stopped_by == StopCause::Interrupted) return interruptExitCode();
  return kDone;
}

}  // namespace cedplan::cli
