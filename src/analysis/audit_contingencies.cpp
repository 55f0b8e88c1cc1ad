// N-1 of the audit: each line out in turn; islanding named, else the rigorous bounds, the DC
// synchronization value and λ* over the range, in parallel on the WorkerPool.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "cedplan/analysis/audit.hpp"
#include "cedplan/model/worker_pool.hpp"

namespace cedplan {

Network withoutLine(const Network& network, LineIndex outage) {
  std::vector<Line> lines;
  lines.reserve(network.numLines());
  for (std::size_t l = 0; l < network.numLines(); ++l)
    if (l != outage.value()) lines.push_back(network.line(LineIndex{l}));
  return Network(network.name(), network.buses(), std::move(lines));
}

std::vector<std::vector<BusIndex>> components(const Network& network) {
  std::vector<std::vector<BusIndex>> parts;
  std::vector<bool> seen(network.numBuses(), false);
  for (std::size_t start = 0; start < network.numBuses(); ++start) {
    if (seen[start]) continue;
    std::vector<BusIndex> part{BusIndex{start}};
    seen[start] = true;
    for (std::size_t i = 0; i < part.size(); ++i)
      for (const Incidence& inc : network.incident(part[i]))
        if (!seen[inc.neighbor.value()]) {
          seen[inc.neighbor.value()] = true;
          part.push_back(inc.neighbor);
        }
    std::sort(part.begin(), part.end());
    parts.push_back(std::move(part));
  }
  return parts;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ContingencyAudit auditOutage(const Network& network, const AuditOptions& options, LineIndex outage) {
  ContingencyAudit result;
  result.outage = outage;
  const Network reduced = withoutLine(network, outage);
  result.islands = components(reduced);
  result.bound.assign(network.numLines(), kNaN);
  result.loading.assign(network.numLines(), kNaN);
  if (result.islands.size() > 1) {
    result.islanding = true;
    return result;
  }
  result.islands.clear();
  const FlowBounds bounds = boundLineFlows(reduced, KeyLineSet(reduced.numLines()), BoundOptions{options.contingency_method});
  result.status = bounds.status;
  if (bounds.status == BoundsStatus::Ok) {
    for (std::size_t m = 0; m < reduced.numLines(); ++m) {
      const std::size_t l = m < outage.value() ? m : m + 1;  // back to the network's line index
      const double bound = std::max(bounds.lines[m].ub, -bounds.lines[m].lb);
      result.bound[l] = bound;
      result.loading[l] = bound / network.line(LineIndex{l}).pmax;
      if (!result.worst_line || result.loading[l] > result.worst_loading) {
        result.worst_line = LineIndex{l};
        result.worst_loading = result.loading[l];
      }
      if (!bounds.lines[m].ok) result.overloaded.push_back(LineIndex{l});
    }
  }
  double lower = 0.0;
  if (const std::optional<Ptdf> ptdf = computePtdf(reduced)) {
    const SyncConditions sync = syncConditionsOverRange(reduced, *ptdf);
    result.dcb_value = sync.dcb_value;
    if (sync.dcb_value > 0.0) lower = 1.0 / sync.dcb_value;
  }
  result.loadability = rangeLoadability(reduced, lower, options.loadability);
  // Its critical cut names lines of the reduced network: back to the network's indices.
  if (result.loadability.critical_cut)
    for (LineIndex& l : result.loadability.critical_cut->lines)
      if (l.value() >= outage.value()) l = LineIndex{l.value() + 1};
  return result;
}

}  // namespace

void auditContingencies(const Network& network, const AuditOptions& options, NetworkAudit& audit) {
  const std::size_t count = network.numLines();
  std::vector<std::optional<ContingencyAudit>> results(count);
  std::atomic<std::size_t> done{0};
  WorkerPool pool(std::max<std::size_t>(1, std::min(options.threads, count)));
  pool.run(count, [&](std::size_t i, std::size_t) {
    if (options.progress.stopRequested()) return;
    results[i] = auditOutage(network, options, LineIndex{i});
    options.progress.advance(ProgressStage::Audit, ++done, count);
  });
  for (std::optional<ContingencyAudit>& r : results) {
    if (r) audit.contingencies.push_back(std::move(*r));
    else audit.interrupted = true;
  }
  if (audit.interrupted) audit.stopped_by = options.progress.stopCause();
  // Islanding first (in line order), then the smallest margin first.
  std::stable_sort(audit.contingencies.begin(), audit.contingencies.end(),
                   [](const ContingencyAudit& a, const ContingencyAudit& b) {
                     if (a.islanding != b.islanding) return a.islanding;
                     if (a.islanding) return false;
                     return a.margin() < b.margin();
                   });
}

}  // namespace cedplan
