#include "io/matpower_branch_reduction.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "cedplan/io/diagnostic.hpp"
#include "io/matpower_number_text.hpp"

namespace cedplan::io::detail {

namespace {

std::string pairText(const PowerCase& pc, std::size_t a, std::size_t b) {
  return pc.buses[a].id + "-" + pc.buses[b].id;
}

double combinedRating(double a, double b) {
  if (a > 0.0 && b > 0.0) return std::min(a, b);
  return std::max(a, b);  // the rated one, or 0 when neither is rated
}

}  // namespace

SeriesReduction combineNonPositiveReactances(std::vector<WorkBranch> branches, const std::vector<bool>& passive,
                                             const PowerCase& pc) {
  SeriesReduction out;
  std::vector<bool> alive(branches.size(), true);
  std::vector<std::vector<std::size_t>> incident(pc.buses.size());
  for (std::size_t i = 0; i < branches.size(); ++i) {
    incident[branches[i].from].push_back(i);
    incident[branches[i].to].push_back(i);
  }
  const auto aliveAt = [&](std::size_t bus) {
    std::vector<std::size_t> at;
    for (const std::size_t i : incident[bus]) {
      if (alive[i]) at.push_back(i);
    }
    return at;
  };
  std::vector<Diagnostic> problems;
  for (std::size_t i = 0; i < branches.size(); ++i) {
    if (!alive[i] || branches[i].x_pu > 0.0) continue;
    std::string why;
    bool combined = false;
    for (const std::size_t k : {branches[i].from, branches[i].to}) {
      const std::vector<std::size_t> at = aliveAt(k);
      if (!passive[k]) {
        why += "; bus " + pc.buses[k].id + " is not passive (generator, load or reference bus)";
        continue;
      }
      if (at.size() != 2) {
        why += "; bus " + pc.buses[k].id + " has " + std::to_string(at.size()) + " branches, not 2";
        continue;
      }
      const std::size_t o = at[0] == i ? at[1] : at[0];
      const WorkBranch& other = branches[o];
      const WorkBranch& self = branches[i];
      const double x = self.x_pu + other.x_pu;
      const std::size_t far_other = other.from == k ? other.to : other.from;
      const std::size_t far_self = self.from == k ? self.to : self.from;
      if (!(x > 0.0) || far_other == far_self) {
        why += "; through bus " + pc.buses[k].id + " the total x = " + numberText(x) + " is not > 0";
        continue;
      }
      const bool other_first = other.members.front() < self.members.front();
      WorkBranch merged;
      merged.from = other_first ? far_other : far_self;
      merged.to = other_first ? far_self : far_other;
      merged.x_pu = x;
      merged.rating_pu = combinedRating(self.rating_pu, other.rating_pu);
      merged.members = other.members;
      merged.members.insert(merged.members.end(), self.members.begin(), self.members.end());
      std::sort(merged.members.begin(), merged.members.end());
      const WorkBranch& first = other_first ? other : self;
      const WorkBranch& second = other_first ? self : other;
      merged.series_note = "series: " + pairText(pc, first.from, first.to) + " (x = " + numberText(first.x_pu) + ") + " +
                           pairText(pc, second.from, second.to) + " (x = " + numberText(second.x_pu) +
                           ") through passive bus " + pc.buses[k].id + " (eliminated)";
      out.notes.push_back("branch " + pairText(pc, self.from, self.to) + " with x = " + numberText(self.x_pu) + " (" +
                          pc.branches[self.members.front()].source.key + ") combined in series with " +
                          pairText(pc, other.from, other.to) + " through passive bus " + pc.buses[k].id +
                          ": line " + pairText(pc, merged.from, merged.to) + " with x = " + numberText(x) +
                          ", bus " + pc.buses[k].id + " eliminated");
      out.eliminated.push_back(k);
      alive[i] = false;
      alive[o] = false;
      incident[merged.from].push_back(branches.size());
      incident[merged.to].push_back(branches.size());
      branches.push_back(std::move(merged));
      alive.push_back(true);
      combined = true;
      break;
    }
    if (!combined) {
      const SourceRow& at = pc.branches[branches[i].members.front()].source;
      problems.push_back({at.file, at.line, at.column,
                          "branch " + pairText(pc, branches[i].from, branches[i].to) + " has x = " +
                              numberText(branches[i].x_pu) + " <= 0 (series compensation or a zero-impedance branch)",
                          at.key,
                          "B = 1/x > 0; an x <= 0 branch is accepted only in series with one other branch through a "
                          "passive bus of degree 2 with a positive total x" +
                              why});
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  for (std::size_t i = 0; i < branches.size(); ++i) {
    if (alive[i]) out.branches.push_back(std::move(branches[i]));
  }
  std::stable_sort(out.branches.begin(), out.branches.end(),
                   [](const WorkBranch& a, const WorkBranch& b) { return a.members.front() < b.members.front(); });
  return out;
}

std::vector<MergedLine> mergeParallel(const std::vector<WorkBranch>& branches, const std::vector<double>& pmax) {
  std::vector<MergedLine> lines;
  std::vector<double> min_ratio;  // min_i pmax_i / B_i per line
  std::unordered_map<std::uint64_t, std::size_t> by_pair;
  by_pair.reserve(branches.size());
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const WorkBranch& b = branches[i];
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(b.from, b.to)) << 32) | std::max(b.from, b.to);
    const double susceptance = 1.0 / b.x_pu;
    const auto [it, fresh] = by_pair.try_emplace(key, lines.size());
    if (fresh) {
      lines.push_back({b.from, b.to, 0.0, 0.0, {}});
      min_ratio.push_back(std::numeric_limits<double>::infinity());
    }
    MergedLine& line = lines[it->second];
    line.susceptance += susceptance;
    line.parts.push_back(i);
    min_ratio[it->second] = std::min(min_ratio[it->second], pmax[i] / susceptance);
  }
  for (std::size_t l = 0; l < lines.size(); ++l) {
    lines[l].pmax = lines[l].parts.size() == 1 ? pmax[lines[l].parts.front()] : lines[l].susceptance * min_ratio[l];
  }
  return lines;
}

}  // namespace cedplan::io::detail
