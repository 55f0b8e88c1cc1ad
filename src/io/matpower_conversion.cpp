#include "io/matpower_conversion.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "cedplan/model/validation.hpp"
#include "io/matpower_branch_reduction.hpp"
#include "io/matpower_number_text.hpp"

namespace cedplan::io::detail {

namespace {

constexpr std::size_t kListedInNote = 12;  // ids named in a note before "..."

struct BusGeneration {
  std::size_t in_service = 0;
  std::size_t out_of_service = 0;
  double pmin_mw = 0.0;
  double pmax_mw = 0.0;
};

std::string idList(const PowerCase& pc, const std::vector<std::size_t>& buses) {
  std::string text;
  for (std::size_t i = 0; i < buses.size() && i < kListedInNote; ++i) text += (i ? ", " : "") + pc.buses[buses[i]].id;
  if (buses.size() > kListedInNote) text += ", ... (" + std::to_string(buses.size()) + " in all)";
  return text;
}

std::string rowList(const PowerCase& pc, const std::vector<std::size_t>& branches) {
  std::string text;
  for (std::size_t i = 0; i < branches.size(); ++i) text += (i ? ", " : "") + pc.branches[branches[i]].source.key;
  return text;
}

class Converter {
 public:
  Converter(const PowerCase& pc, const ImportOptions& options, bool voltage_from_case)
      : pc_(pc), opt_(options), voltage_from_case_(voltage_from_case) {}

  ConvertedNetwork run() {
    out_.summary.source_buses = pc_.buses.size();
    out_.summary.source_branches = pc_.branches.size();
    for (std::size_t b = 0; b < pc_.buses.size(); ++b) position_[pc_.buses[b].id] = b;
    keep_.assign(pc_.buses.size(), true);
    dropIsolatedBuses();
    collectGeneration();
    std::vector<WorkBranch> selected = selectBranches();
    SeriesReduction series = combineNonPositiveReactances(std::move(selected), passiveBuses(), pc_);
    for (const std::size_t k : series.eliminated) keep_[k] = false;
    for (std::string& n : series.notes) warn(std::move(n));
    out_.summary.series_eliminated = series.eliminated.size();
    const std::vector<double> pmax = branchLimits(series.branches);
    std::vector<MergedLine> lines = mergeParallel(series.branches, pmax);
    lines = keepLargestIsland(std::move(lines));
    build(series.branches, lines);
    writeConventions();
    return std::move(out_);
  }

 private:
  void info(std::string text) { out_.notes.push_back({ImportNote::Level::Info, std::move(text)}); }
  void warn(std::string text) { out_.notes.push_back({ImportNote::Level::Warning, std::move(text)}); }

  [[nodiscard]] double voltage(std::size_t b) const { return voltage_from_case_ ? pc_.buses[b].vm_pu : 1.0; }

  void dropIsolatedBuses() {
    std::vector<std::size_t> isolated;
    for (std::size_t b = 0; b < pc_.buses.size(); ++b) {
      if (pc_.buses[b].type == CaseBusType::Isolated) {
        keep_[b] = false;
        isolated.push_back(b);
      }
    }
    if (!isolated.empty()) warn("isolated buses (type 4) dropped: " + idList(pc_, isolated));
    out_.summary.dropped_buses += isolated.size();
  }

  void collectGeneration() {
    generation_.assign(pc_.buses.size(), {});
    for (const CaseGenerator& g : pc_.generators) {
      BusGeneration& at = generation_[position_.at(g.bus)];
      if (!g.in_service) {
        ++at.out_of_service;
        ++skipped_generators_;
        continue;
      }
      ++at.in_service;
      at.pmin_mw += g.pmin_mw;
      at.pmax_mw += g.pmax_mw;
    }
    if (skipped_generators_ > 0) info(std::to_string(skipped_generators_) + " out-of-service generators skipped");
  }

  std::vector<WorkBranch> selectBranches() {
    std::vector<WorkBranch> selected;
    std::vector<std::string> loops;
    for (std::size_t i = 0; i < pc_.branches.size(); ++i) {
      const CaseBranch& br = pc_.branches[i];
      if (!br.in_service && !opt_.include_out_of_service) {
        ++out_.summary.skipped_out_of_service;
        continue;
      }
      const std::size_t from = position_.at(br.from);
      const std::size_t to = position_.at(br.to);
      if (!keep_[from] || !keep_[to]) continue;
      if (from == to) {
        loops.push_back(br.source.key);
        continue;
      }
      if (br.tap_ratio != 0.0 && br.tap_ratio != 1.0) ++taps_folded_;
      if (br.shift_deg != 0.0) ++shifts_ignored_;
      const double tap = br.tap_ratio == 0.0 ? 1.0 : br.tap_ratio;
      selected.push_back({from, to, br.x_pu * tap, br.rate_a_mva / pc_.base_mva, {i}, {}});
    }
    if (out_.summary.skipped_out_of_service > 0) {
      info(std::to_string(out_.summary.skipped_out_of_service) +
           " out-of-service branches left out (--include-out-of-service takes them)");
    }
    if (!loops.empty()) warn("branches from a bus to itself ignored: " + std::to_string(loops.size()));
    return selected;
  }

  std::vector<bool> passiveBuses() const {
    std::vector<bool> passive(pc_.buses.size());
    for (std::size_t b = 0; b < pc_.buses.size(); ++b) {
      passive[b] = keep_[b] && pc_.buses[b].type != CaseBusType::Reference && generation_[b].in_service == 0 &&
                   pc_.buses[b].pd_mw == 0.0;
    }
    return passive;
  }

  // pmax of each branch on its own: rating, or a fraction of C when unrated or rated >= C.
  std::vector<double> branchLimits(const std::vector<WorkBranch>& branches) {
    std::vector<double> pmax(branches.size());
    branch_comment_.assign(branches.size(), {});
    for (std::size_t i = 0; i < branches.size(); ++i) {
      const WorkBranch& b = branches[i];
      const double capacity = (1.0 / b.x_pu) * voltage(b.from) * voltage(b.to);
      if (b.rating_pu == 0.0) {
        pmax[i] = opt_.unrated_pmax_fraction * capacity;
        ++out_.summary.unrated_lines;
      } else if (b.rating_pu >= capacity) {
        pmax[i] = opt_.pmax_clamp_fraction * capacity;
        ++out_.summary.clamped_lines;
        branch_comment_[i] = "rating " + numberText(b.rating_pu) + " p.u. >= C = " + numberText(capacity) +
                             ": pmax = " + numberText(opt_.pmax_clamp_fraction) + " C";
        warn("branch " + pc_.buses[b.from].id + "-" + pc_.buses[b.to].id + " (" +
             pc_.branches[b.members.front()].source.key + "): " + branch_comment_[i]);
      } else {
        pmax[i] = b.rating_pu;
      }
    }
    return pmax;
  }

  // Keeps the largest connected part (ties: the one with the reference bus, then the first).
  std::vector<MergedLine> keepLargestIsland(std::vector<MergedLine> lines) {
    std::vector<std::size_t> parent(pc_.buses.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](std::size_t b) {
      while (parent[b] != b) b = parent[b] = parent[parent[b]];
      return b;
    };
    for (const MergedLine& l : lines) parent[find(l.from)] = find(l.to);
    std::vector<std::size_t> size(pc_.buses.size(), 0);
    std::vector<bool> has_reference(pc_.buses.size(), false);
    for (std::size_t b = 0; b < pc_.buses.size(); ++b) {
      if (!keep_[b]) continue;
      ++size[find(b)];
      if (pc_.buses[b].type == CaseBusType::Reference) has_reference[find(b)] = true;
    }
    std::size_t best = pc_.buses.size();
    for (std::size_t b = 0; b < pc_.buses.size(); ++b) {
      if (!keep_[b] || find(b) != b) continue;
      if (best == pc_.buses.size() || size[b] > size[best] ||
          (size[b] == size[best] && has_reference[b] && !has_reference[best])) {
        best = b;
      }
    }
    std::vector<std::size_t> dropped;
    for (std::size_t b = 0; b < pc_.buses.size(); ++b) {
      if (keep_[b] && find(b) != best) {
        keep_[b] = false;
        dropped.push_back(b);
      }
    }
    if (!dropped.empty()) {
      warn(std::to_string(dropped.size()) + " buses outside the largest connected part dropped: " +
           idList(pc_, dropped));
      out_.summary.dropped_buses += dropped.size();
      if (best < has_reference.size() && !has_reference[best]) {
        warn("the reference bus is not in the kept part");
      }
    }
    std::erase_if(lines, [&](const MergedLine& l) { return !keep_[l.from]; });
    return lines;
  }

  void build(const std::vector<WorkBranch>& branches, const std::vector<MergedLine>& lines) {
    std::vector<Bus> buses;
    std::vector<std::size_t> index(pc_.buses.size(), 0);
    std::vector<std::size_t> source_of_bus;
    bool infinite_taken = false;
    for (std::size_t b = 0; b < pc_.buses.size(); ++b) {
      if (!keep_[b]) continue;
      index[b] = buses.size();
      source_of_bus.push_back(b);
      std::string comment;
      buses.push_back(makeBus(b, infinite_taken, comment));
      out_.bus_comments.push_back(std::move(comment));
    }
    std::vector<Line> out_lines;
    std::vector<std::size_t> source_of_line;
    for (const MergedLine& m : lines) {
      Line line;
      line.from = BusIndex{index[m.from]};
      line.to = BusIndex{index[m.to]};
      line.id = pc_.buses[m.from].id + "-" + pc_.buses[m.to].id;
      line.susceptance = m.susceptance;
      line.pmax = m.pmax;
      std::string comment;
      std::vector<std::size_t> members;
      for (const std::size_t p : m.parts) {
        const WorkBranch& wb = branches[p];
        members.insert(members.end(), wb.members.begin(), wb.members.end());
        if (!wb.series_note.empty()) comment += (comment.empty() ? "" : "; ") + wb.series_note;
        if (!branch_comment_[p].empty()) comment += (comment.empty() ? "" : "; ") + branch_comment_[p];
      }
      if (m.parts.size() > 1) {
        ++out_.summary.parallel_groups;
        out_.summary.parallel_absorbed += m.parts.size() - 1;
        comment = std::to_string(m.parts.size()) + " parallel branches merged (" + rowList(pc_, members) + ")" +
                  (comment.empty() ? "" : "; " + comment);
      }
      const double capacity = line.susceptance * buses[index[m.from]].voltage * buses[index[m.to]].voltage;
      if (!(line.pmax < capacity)) line.pmax = opt_.pmax_clamp_fraction * capacity;  // rounding guard
      source_of_line.push_back(members.front());
      out_lines.push_back(std::move(line));
      out_.line_comments.push_back(std::move(comment));
    }
    if (out_.summary.parallel_groups > 0) {
      info(std::to_string(out_.summary.parallel_groups) + " lines merge parallel branches (" +
           std::to_string(out_.summary.parallel_absorbed) + " branches absorbed)");
    }
    out_.summary.buses = buses.size();
    out_.summary.lines = out_lines.size();
    out_.network = Network(pc_.name, std::move(buses), std::move(out_lines));
    checkResult(source_of_bus, source_of_line);
  }

  Bus makeBus(std::size_t b, bool& infinite_taken, std::string& comment) {
    const CaseBus& cb = pc_.buses[b];
    const BusGeneration& gen = generation_[b];
    Bus bus;
    bus.id = cb.id;
    bus.voltage = voltage(b);
    const double injection = cb.pd_mw < 0.0 ? -cb.pd_mw / pc_.base_mva : 0.0;
    bus.pl_max = cb.pd_mw > 0.0 ? cb.pd_mw * opt_.load_range / pc_.base_mva : 0.0;
    if (cb.type == CaseBusType::Reference && opt_.slack_as_infinite && !infinite_taken) {
      infinite_taken = true;
      bus.kind = BusKind::Infinite;
      bus.pg_min = -std::numeric_limits<double>::infinity();
      bus.pg_max = std::numeric_limits<double>::infinity();
      out_.summary.infinite_bus = bus.id;
      comment = "reference bus -> infinite (--slack-as-infinite)";
      if (gen.in_service > 0) comment += "; its " + std::to_string(gen.in_service) + " generator(s) absorbed";
      if (injection > 0.0) comment += "; Pd < 0 absorbed";
      return bus;
    }
    if (cb.type == CaseBusType::Reference && opt_.slack_as_infinite) {
      warn("reference bus " + cb.id + " is not made infinite: only one infinite bus is supported");
    }
    if (gen.in_service > 0) {
      bus.kind = BusKind::Inverter;
      bus.droop_gain = opt_.droop_gain;
      bus.load_damping = opt_.inverter_load_damping;
      bus.pg_min = gen.pmin_mw / pc_.base_mva + injection;
      bus.pg_max = gen.pmax_mw / pc_.base_mva + injection;
      ++out_.summary.inverters;
      if (gen.in_service > 1) comment = std::to_string(gen.in_service) + " generators summed";
    } else if (opt_.storage_at_loads > 0.0 && cb.pd_mw > 0.0) {
      const double range = opt_.storage_at_loads * cb.pd_mw / pc_.base_mva;
      bus.kind = BusKind::Inverter;
      bus.droop_gain = opt_.droop_gain;
      bus.load_damping = opt_.inverter_load_damping;
      bus.pg_min = -range;
      bus.pg_max = range;
      ++out_.summary.inverters;
      comment = "storage inverter at a load bus (--storage-at-loads)";
    } else {
      bus.kind = BusKind::Network;
      bus.load_damping = opt_.network_load_damping;
      bus.pg_min = injection;
      bus.pg_max = injection;
      ++out_.summary.network_buses;
    }
    if (cb.type == CaseBusType::Reference) comment += std::string(comment.empty() ? "" : "; ") + "reference bus";
    if (injection > 0.0) {
      ++negative_loads_;
      comment += std::string(comment.empty() ? "" : "; ") + "Pd = " + numberText(cb.pd_mw) +
                 " MW < 0: constant injection added to pg_min and pg_max, pl_max = 0";
    }
    return bus;
  }

  // The result must pass the loader's own semantic checks; a failure here points at the row.
  void checkResult(const std::vector<std::size_t>& source_of_bus, const std::vector<std::size_t>& source_of_line) {
    std::vector<Diagnostic> problems;
    for (const ModelProblem& p : checkNetwork(out_.network)) {
      SourceRow at;
      if (p.element.kind == ElementRef::Kind::Bus) at = pc_.buses[source_of_bus[p.element.index]].source;
      if (p.element.kind == ElementRef::Kind::Line) at = pc_.branches[source_of_line[p.element.index]].source;
      problems.push_back({at.file.empty() ? pc_.name : at.file, at.line, at.column,
                          "imported network is invalid: " + p.what, at.key.empty() ? p.key : at.key + " " + p.key,
                          p.expected});
    }
    if (!problems.empty()) throw InputError(std::move(problems));
  }

  void writeConventions() {
    auto& c = out_.conventions;
    const std::string base = numberText(pc_.base_mva);
    c.push_back("per unit: powers in p.u. on S_base = baseMVA = " + base + " MVA; B = 1/(x*ratio), x in p.u.: " +
                "transformer taps folded in as in MATPOWER's DC model (ratio 0 -> 1; " + std::to_string(taps_folded_) +
                " branches with ratio != 1); r, line charging b and bus shunts ignored (lossless model, SPEC 2); " +
                "phase shifts ignored (" + std::to_string(shifts_ignored_) + " branches have one)");
    c.push_back(voltage_from_case_ ? "V = Vm of each bus (--use-case-voltage)"
                                   : "V = 1.0 p.u. at every bus (Vm of the case ignored; key V omitted = 1.0)");
    c.push_back("pmax = rateA/baseMVA; rateA = 0 (unlimited) -> pmax = " + numberText(opt_.unrated_pmax_fraction) +
                "*C (" + std::to_string(out_.summary.unrated_lines) + " branches); rateA >= C -> pmax = " +
                numberText(opt_.pmax_clamp_fraction) + "*C (" + std::to_string(out_.summary.clamped_lines) +
                " branches); C = B*V_from*V_to");
    c.push_back("parallel branches merged into one line: B = sum B_i, pmax = B*min_i(pmax_i/B_i) (" +
                std::to_string(out_.summary.parallel_absorbed) + " branches absorbed into " +
                std::to_string(out_.summary.parallel_groups) + " lines)");
    c.push_back("x <= 0 branches combined in series through a passive degree-2 bus, x summed, bus eliminated (" +
                std::to_string(out_.summary.series_eliminated) + " buses)");
    c.push_back(opt_.include_out_of_service
                    ? "out-of-service branches included (--include-out-of-service)"
                    : "out-of-service branches left out (" + std::to_string(out_.summary.skipped_out_of_service) + ")");
    c.push_back("generators: in-service ones summed per bus -> inverter, pg_min = sum Pmin/baseMVA, pg_max = sum "
                "Pmax/baseMVA, R = " + numberText(opt_.droop_gain) + " rad/s per p.u., D_load = " +
                numberText(opt_.inverter_load_damping) + "; out-of-service generators skipped (" +
                std::to_string(skipped_generators_) + ")");
    c.push_back("buses without generator -> network, D_load = " + numberText(opt_.network_load_damping) +
                ", pg_min = pg_max = 0");
    c.push_back("pl_max = Pd*load_range/baseMVA, load_range = " + numberText(opt_.load_range) +
                "; Pd < 0 -> constant injection -Pd/baseMVA added to pg_min and pg_max, pl_max = 0 (" +
                std::to_string(negative_loads_) + " buses)");
    c.push_back(opt_.slack_as_infinite ? "reference bus (type 3) -> infinite (--slack-as-infinite)"
                                       : "reference bus (type 3) -> kind from its generators (no --slack-as-infinite)");
    c.push_back("islands: only the largest connected part is kept; isolated buses (type 4) dropped (" +
                std::to_string(out_.summary.dropped_buses) + " buses dropped in all)");
    c.push_back("bus ids = source bus numbers/names; line ids = \"<from>-<to>\" of the first branch");
  }

  const PowerCase& pc_;
  const ImportOptions& opt_;
  bool voltage_from_case_;
  ConvertedNetwork out_;
  std::unordered_map<std::string, std::size_t> position_;
  std::vector<bool> keep_;
  std::vector<BusGeneration> generation_;
  std::vector<std::string> branch_comment_;
  std::size_t skipped_generators_ = 0;
  std::size_t taps_folded_ = 0;
  std::size_t shifts_ignored_ = 0;
  std::size_t negative_loads_ = 0;
};

Diagnostic optionProblem(const std::string& flag, const std::string& value, const std::string& rule) {
  return {"command line", 0, 0, flag + " = " + value, flag, rule};
}

}  // namespace

ConvertedNetwork convertPowerCase(const PowerCase& power_case, const ImportOptions& options, bool voltage_from_case) {
  return Converter(power_case, options, voltage_from_case).run();
}

std::vector<Diagnostic> checkImportOptions(const ImportOptions& o) {
  std::vector<Diagnostic> problems;
  for (const OptionProblem& p : optionProblems(o)) {
    std::string flag = "--" + p.option;
    std::replace(flag.begin(), flag.end(), '_', '-');
    problems.push_back(optionProblem(flag, p.value, p.rule));
  }
  return problems;
}

}  // namespace cedplan::io::detail
