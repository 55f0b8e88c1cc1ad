#include "cedplan/analysis/audit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "cedplan/analysis/flow_relaxation.hpp"

namespace cedplan {

std::vector<std::string> auditOptionProblems(const AuditOptions& options) {
  std::vector<std::string> problems;
  const auto rigorous = [](BoundMethod m) { return m == BoundMethod::Lp || m == BoundMethod::Kvl; };
  if (!rigorous(options.method))
    problems.push_back("method = " + std::string(toString(options.method)) + ": must be lp or kvl (Procedure 5.1 cannot bound a key-free cycle)");
  if (!rigorous(options.contingency_method))
    problems.push_back("contingency_method = " + std::string(toString(options.contingency_method)) + ": must be lp or kvl");
  return problems;
}

namespace {

// The range point where the relaxation attains each line's worst bound (the "corner").
void findCorners(const Network& network, const NetworkAudit& audit, std::vector<LineAudit>& lines) {
  FlowRelaxationOptions options;
  options.angle_law = audit.method == BoundMethod::Kvl;
  options.angle_domains = audit.bounds.angle_domains;
  FlowRelaxation relaxation(network, KeyLineSet(network.numLines()), options);
  for (LineAudit& line : lines) {
    if (!std::isfinite(line.bound)) continue;
    const FlowExtreme e = relaxation.extremeFlow(line.line, line.sense);
    if (e.status == LpStatus::Optimal) line.corner = e.point;
  }
}

}  // namespace

NetworkAudit auditNetwork(const Network& network, const AuditOptions& options) {
  NetworkAudit audit;
  audit.method = options.method;
  audit.contingency_mode = options.contingencies;
  audit.contingency_method = options.contingency_method;
  const std::size_t num_lines = network.numLines();
  audit.bounds = boundLineFlows(network, KeyLineSet(num_lines), BoundOptions{options.method});

  const std::optional<Ptdf> ptdf = computePtdf(network);
  DcWorstCase dc;
  if (ptdf) {
    dc = dcWorstCase(network, *ptdf);
    audit.sync = syncConditionsOverRange(network, *ptdf);
  }
  audit.dc_feasible = dc.feasible;

  if (audit.bounds.status == BoundsStatus::Ok) {
    for (std::size_t l = 0; l < num_lines; ++l) {
      const LineFlowBounds& b = audit.bounds.lines[l];
      LineAudit row;
      row.line = LineIndex{l};
      row.ub = b.ub;
      row.lb = b.lb;
      row.sense = b.ub >= -b.lb ? 1 : -1;
      row.bound = std::max(b.ub, -b.lb);
      row.loading = row.bound / network.line(row.line).pmax;
      row.needs_ced = !b.ok;
      if (dc.feasible) {
        row.dc_max = dc.lines[l].max_flow;
        row.dc_min = dc.lines[l].min_flow;
      }
      audit.lines.push_back(std::move(row));
    }
    findCorners(network, audit, audit.lines);
    audit.ranking.resize(num_lines);
    std::iota(audit.ranking.begin(), audit.ranking.end(), 0);
    std::stable_sort(audit.ranking.begin(), audit.ranking.end(),
                     [&](std::size_t i, std::size_t j) { return audit.lines[i].loading > audit.lines[j].loading; });
    for (const LineAudit& row : audit.lines)
      if (row.needs_ced) audit.ced_lines.push_back(row.line);
  }

  const double lower = audit.sync.available && audit.sync.dcb_value > 0.0 ? 1.0 / audit.sync.dcb_value : 0.0;
  audit.loadability = rangeLoadability(network, lower, options.loadability);

  if (options.contingencies == ContingencyMode::N1) auditContingencies(network, options, audit);
  return audit;
}

}  // namespace cedplan
