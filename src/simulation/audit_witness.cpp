#include "cedplan/simulation/audit_witness.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cedplan/analysis/dc_worst_case.hpp"
#include "cedplan/model/worker_pool.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/key_line_witness.hpp"

namespace cedplan {

namespace {

struct Candidate {
  std::string source;
  Injections point;
};

Injections blend(const Injections& a, const Injections& b, double t) {
  Injections x = a;
  for (std::size_t k = 0; k < x.pref.size(); ++k) {
    x.pref[k] = (1.0 - t) * a.pref[k] + t * b.pref[k];
    x.pload[k] = (1.0 - t) * a.pload[k] + t * b.pload[k];
  }
  return x;
}

}  // namespace

std::size_t addWitnesses(const Network& network, NetworkAudit& audit, const WitnessOptions& options) {
  if (audit.lines.empty()) return 0;
  std::vector<Candidate> candidates;
  std::vector<std::optional<Injections>> dc_corner(audit.lines.size());
  const DcWorstCase dc = dcWorstCase(network);
  for (const LineAudit& row : audit.lines) {
    const std::string& id = network.line(row.line).id;
    if (row.corner) candidates.push_back({std::string("bound ") + (row.sense > 0 ? "max " : "min ") + id, *row.corner});
    if (dc.feasible) {
      const DcLineWorstCase& d = dc.lines[row.line.value()];
      const bool up = d.max_flow >= -d.min_flow;
      dc_corner[row.line.value()] = inputsForInjections(network, up ? d.max_injections : d.min_injections);
      candidates.push_back({std::string("dc ") + (up ? "max " : "min ") + id, *dc_corner[row.line.value()]});
    }
  }
  // Blends of the two corners of the most loaded lines: range points too (the box is convex).
  for (std::size_t r = 0; r < std::min(options.refined_lines, audit.ranking.size()); ++r) {
    const LineAudit& row = audit.lines[audit.ranking[r]];
    if (!row.corner || !dc_corner[row.line.value()]) continue;
    for (const double t : {0.25, 0.5, 0.75})
      candidates.push_back({"blend " + std::to_string(static_cast<int>(t * 100)) + "% dc " + network.line(row.line).id,
                            blend(*row.corner, *dc_corner[row.line.value()], t)});
  }
  std::vector<std::optional<std::vector<double>>> flows(candidates.size());
  WorkerPool pool(std::max<std::size_t>(1, options.threads));
  pool.run(candidates.size(), [&](std::size_t i, std::size_t) {
    const Equilibrium eq = findEquilibrium(network, {}, candidates[i].point);
    if (!eq.converged()) return;
    std::vector<double> f(network.numLines());
    for (std::size_t l = 0; l < network.numLines(); ++l) {
      const Line& line = network.line(LineIndex{l});
      f[l] = network.capacity(LineIndex{l}) * std::sin(eq.angles[line.from.value()] - eq.angles[line.to.value()]);
    }
    flows[i] = std::move(f);
  });
  // The lines over pmax also get their key-line witness search (sequential LP from their corner
  // with the other lines within their limits, key_line_witness.hpp): a cohesive equilibrium of the
  // range too, often more loading than the corners above.
  std::vector<LineIndex> over;
  for (const LineAudit& row : audit.lines)
    if (row.needs_ced) over.push_back(row.line);
  const std::vector<std::optional<KeyLineWitness>> key_witnesses =
      findKeyLineWitnesses(network, over, {std::max<std::size_t>(1, options.threads)});
  std::size_t found = 0;
  for (std::size_t i = 0; i < over.size(); ++i) {
    const std::optional<KeyLineWitness>& w = key_witnesses[i];
    if (!w) continue;
    ++found;
    LineAudit& row = audit.lines[over[i].value()];
    if (!row.witness || std::abs(w->flow) > *row.witness) {
      row.witness = std::abs(w->flow);
      row.witness_flow = w->flow;
      row.witness_point = w->point;
      row.witness_source = "sequential LP, other lines within pmax";
    }
  }
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!flows[i]) continue;
    ++found;
    for (LineAudit& row : audit.lines) {
      const double f = (*flows[i])[row.line.value()];
      if (!row.witness || std::abs(f) > *row.witness) {
        row.witness = std::abs(f);
        row.witness_flow = f;
        row.witness_point = candidates[i].point;
        row.witness_source = candidates[i].source;
      }
    }
  }
  return found;
}

}  // namespace cedplan
