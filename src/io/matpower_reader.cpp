#include "io/matpower_reader.hpp"

#include <charconv>
#include <cmath>
#include <unordered_set>

#include "cedplan/io/diagnostic.hpp"
#include "io/matpower_number_text.hpp"

namespace cedplan::io::detail {

namespace {

// 1-based MATPOWER columns (caseformat, version 2).
constexpr std::size_t kBusI = 1, kBusType = 2, kPd = 3, kVm = 8, kBaseKv = 10, kBusColumns = 13;
constexpr std::size_t kGenBus = 1, kGenStatus = 8, kPmax = 9, kPmin = 10, kGenColumns = 10;
constexpr std::size_t kFbus = 1, kTbus = 2, kBrX = 4, kRateA = 6, kTap = 9, kShift = 10, kBrStatus = 11,
                      kBranchColumns = 11;
constexpr double kMaxBusNumber = 2147483647.0;

class Reader {
 public:
  Reader(const MatpowerFileContent& content, const std::string& file, bool need_voltages)
      : content_(content), file_(file), need_voltages_(need_voltages) {}

  PowerCase run() {
    result_.name = content_.function_name;
    readBase();
    readBuses();
    readGenerators();
    readBranches();
    if (problems_.empty()) applyConversions();
    if (!problems_.empty()) throw InputError(std::move(problems_));
    return std::move(result_);
  }

 private:
  void problem(int line, int column, std::string what, std::string key, std::string expected) {
    problems_.push_back({file_, line, column, std::move(what), std::move(key), std::move(expected)});
  }

  static std::string cellKey(const char* matrix, std::size_t row, std::size_t column) {
    return std::string("mpc.") + matrix + "(" + std::to_string(row + 1) + "," + std::to_string(column) + ")";
  }

  SourceRow rowSource(const char* matrix, const std::vector<MatrixCell>& row, std::size_t r) const {
    return {file_, row.front().line, row.front().column, std::string("mpc.") + matrix + "(" + std::to_string(r + 1) + ",:)"};
  }

  // Checks that a matrix exists with enough columns; false when it cannot be read.
  bool usable(const MatlabMatrix& m, const char* name, std::size_t columns, const char* layout) {
    if (!m.present) {
      problem(0, 0, std::string("mpc.") + name + " is missing", std::string("mpc.") + name,
              std::string("a matrix 'mpc.") + name + " = [ ... ];' (" + layout + ")");
      return false;
    }
    if (!m.rows.empty() && m.rows.front().size() < columns) {
      problem(m.rows.front().front().line, m.rows.front().front().column,
              std::string("mpc.") + name + " has " + std::to_string(m.rows.front().size()) + " columns",
              std::string("mpc.") + name, "at least " + std::to_string(columns) + " columns: " + layout);
      return false;
    }
    return true;
  }

  // A finite value; else a problem at the cell.
  bool finite(const std::vector<MatrixCell>& row, std::size_t r, std::size_t c, const char* matrix, const char* name) {
    const MatrixCell& cell = row[c - 1];
    if (std::isfinite(cell.value)) return true;
    problem(cell.line, cell.column, std::string(name) + " = " + numberText(cell.value) + " is not finite",
            cellKey(matrix, r, c), "a finite number");
    return false;
  }

  void readBase() {
    if (!content_.base_mva) {
      problem(0, 0, "mpc.baseMVA is missing", "mpc.baseMVA", "'mpc.baseMVA = 100;' (system MVA base)");
      return;
    }
    const double base = *content_.base_mva;
    if (!(std::isfinite(base) && base > 0.0)) {
      problem(content_.base_line, content_.base_column, "mpc.baseMVA = " + numberText(base), "mpc.baseMVA",
              "a finite MVA base > 0");
    }
    result_.base_mva = base;
  }

  void readBuses() {
    const char* layout = "bus_i type Pd Qd Gs Bs area Vm Va baseKV zone Vmax Vmin";
    if (!usable(content_.bus, "bus", kBusColumns, layout)) return;
    if (content_.bus.rows.empty()) problem(content_.bus.line, content_.bus.column, "mpc.bus has no rows", "mpc.bus", "at least one bus");
    std::unordered_set<std::string> ids;
    for (std::size_t r = 0; r < content_.bus.rows.size(); ++r) {
      const auto& row = content_.bus.rows[r];
      CaseBus bus;
      bus.source = rowSource("bus", row, r);
      const MatrixCell& number = row[kBusI - 1];
      if (!(number.value >= 1.0 && number.value <= kMaxBusNumber && std::floor(number.value) == number.value)) {
        problem(number.line, number.column, "bus number " + numberText(number.value), cellKey("bus", r, kBusI),
                "a positive integer");
      } else {
        bus.id = std::to_string(static_cast<long long>(number.value));
        if (!ids.insert(bus.id).second) {
          problem(number.line, number.column, "bus number " + bus.id + " appears twice", cellKey("bus", r, kBusI),
                  "unique bus numbers");
        }
      }
      const MatrixCell& type = row[kBusType - 1];
      if (type.value == 1.0 || type.value == 2.0 || type.value == 3.0 || type.value == 4.0) {
        bus.type = static_cast<CaseBusType>(static_cast<int>(type.value));
      } else {
        problem(type.line, type.column, "bus type " + numberText(type.value), cellKey("bus", r, kBusType),
                "1 (PQ), 2 (PV), 3 (reference) or 4 (isolated)");
      }
      if (finite(row, r, kPd, "bus", "Pd")) bus.pd_mw = row[kPd - 1].value;
      if (need_voltages_ && finite(row, r, kVm, "bus", "Vm")) {
        bus.vm_pu = row[kVm - 1].value;
        if (!(bus.vm_pu > 0.0)) {
          problem(row[kVm - 1].line, row[kVm - 1].column, "Vm = " + numberText(bus.vm_pu), cellKey("bus", r, kVm),
                  "Vm > 0 p.u. (V is taken from Vm with --use-case-voltage)");
        }
      }
      result_.buses.push_back(std::move(bus));
    }
  }

  void readGenerators() {
    const char* layout = "bus Pg Qg Qmax Qmin Vg mBase status Pmax Pmin ...";
    if (!usable(content_.gen, "gen", kGenColumns, layout)) return;
    for (std::size_t r = 0; r < content_.gen.rows.size(); ++r) {
      const auto& row = content_.gen.rows[r];
      CaseGenerator gen;
      gen.source = rowSource("gen", row, r);
      const double bus_number = row[kGenBus - 1].value;
      gen.bus = isBusNumber(bus_number) ? std::to_string(static_cast<long long>(bus_number)) : "";
      if (gen.bus.empty() || !result_busExists(gen.bus)) {
        problem(row[kGenBus - 1].line, row[kGenBus - 1].column,
                "generator at bus " + numberText(row[kGenBus - 1].value) + ", which is not in mpc.bus",
                cellKey("gen", r, kGenBus), "the number of a bus of mpc.bus");
        continue;
      }
      gen.in_service = row[kGenStatus - 1].value > 0.0;
      if (gen.in_service) {
        const bool ok = finite(row, r, kPmax, "gen", "Pmax") & finite(row, r, kPmin, "gen", "Pmin");
        gen.pmax_mw = row[kPmax - 1].value;
        gen.pmin_mw = row[kPmin - 1].value;
        if (ok && gen.pmin_mw > gen.pmax_mw) {
          problem(row[kPmin - 1].line, row[kPmin - 1].column,
                  "Pmin = " + numberText(gen.pmin_mw) + " exceeds Pmax = " + numberText(gen.pmax_mw),
                  cellKey("gen", r, kPmin), "Pmin <= Pmax for an in-service generator");
        }
      }
      result_.generators.push_back(std::move(gen));
    }
  }

  void readBranches() {
    const char* layout = "fbus tbus r x b rateA rateB rateC ratio angle status ...";
    if (!usable(content_.branch, "branch", kBranchColumns, layout)) return;
    for (std::size_t r = 0; r < content_.branch.rows.size(); ++r) {
      const auto& row = content_.branch.rows[r];
      CaseBranch branch;
      branch.source = rowSource("branch", row, r);
      bool ends_ok = true;
      for (const std::size_t c : {kFbus, kTbus}) {
        const MatrixCell& end = row[c - 1];
        const std::string id = isBusNumber(end.value) ? std::to_string(static_cast<long long>(end.value)) : "";
        if (id.empty() || !result_busExists(id)) {
          problem(end.line, end.column, "branch end " + numberText(end.value) + " is not a bus of mpc.bus",
                  cellKey("branch", r, c), "the number of a bus of mpc.bus");
          ends_ok = false;
        }
        (c == kFbus ? branch.from : branch.to) = id;
      }
      branch.in_service = row[kBrStatus - 1].value != 0.0;
      const bool values_ok = finite(row, r, kBrX, "branch", "x") & finite(row, r, kRateA, "branch", "rateA") &
                             finite(row, r, kTap, "branch", "ratio") & finite(row, r, kShift, "branch", "angle");
      branch.x_pu = row[kBrX - 1].value;
      branch.rate_a_mva = row[kRateA - 1].value;
      branch.tap_ratio = row[kTap - 1].value;
      branch.shift_deg = row[kShift - 1].value;
      if (values_ok && branch.rate_a_mva < 0.0) {
        problem(row[kRateA - 1].line, row[kRateA - 1].column, "rateA = " + numberText(branch.rate_a_mva),
                cellKey("branch", r, kRateA), "rateA >= 0 MVA (0 = unlimited)");
      }
      if (values_ok && branch.tap_ratio < 0.0) {
        problem(row[kTap - 1].line, row[kTap - 1].column, "ratio = " + numberText(branch.tap_ratio),
                cellKey("branch", r, kTap), "a tap ratio >= 0 (0 = no transformer)");
      }
      if (ends_ok) result_.branches.push_back(std::move(branch));
    }
  }

  static bool isBusNumber(double v) { return v >= 1.0 && v <= kMaxBusNumber && std::floor(v) == v; }

  bool result_busExists(const std::string& id) {
    if (bus_ids_.empty()) {
      for (const CaseBus& b : result_.buses) bus_ids_.insert(b.id);
    }
    return bus_ids_.contains(id);
  }

  // Replicates the conversions the case file itself makes after its matrices (README of
  // ../shared/cases/matpower: ohm and kW cases).
  void applyConversions() {
    for (const CaseConversion& c : content_.conversions) {
      switch (c.kind) {
        case CaseConversion::Kind::BranchOhmsToPerUnit: {
          const double kv = content_.bus.rows.empty() ? 0.0 : content_.bus.rows.front()[kBaseKv - 1].value;
          if (!(std::isfinite(kv) && kv > 0.0)) {
            problem(c.line, 1, "the case converts r, x from ohms with baseKV of bus row 1 = " + numberText(kv),
                    "mpc.bus(1,10)", "baseKV > 0");
            return;
          }
          const double z_base = (kv * 1e3) * (kv * 1e3) / (result_.base_mva * 1e6);
          for (CaseBranch& b : result_.branches) b.x_pu /= z_base;
          result_.provenance.push_back("branch x given in ohms, divided by Z_base = (" + numberText(kv) + " kV)^2 / " +
                                       numberText(result_.base_mva) + " MVA = " + numberText(z_base) +
                                       " ohm, as the case file does (line " + std::to_string(c.line) + ")");
          break;
        }
        case CaseConversion::Kind::LoadsKiloToMega:
          for (CaseBus& b : result_.buses) b.pd_mw /= 1e3;
          result_.provenance.push_back("bus Pd given in kW, divided by 1e3 as the case file does (line " +
                                       std::to_string(c.line) + ")");
          break;
        case CaseConversion::Kind::LoadsTimesFactor:
          for (CaseBus& b : result_.buses) b.pd_mw *= c.factor;
          result_.provenance.push_back("bus Pd multiplied by the power factor " + numberText(c.factor) +
                                       " as the case file does (line " + std::to_string(c.line) + ")");
          break;
        case CaseConversion::Kind::ReactiveLoadsOnly:
          result_.provenance.push_back("the case's change of Qd (line " + std::to_string(c.line) +
                                       ") does not enter the lossless model");
          break;
      }
    }
  }

  const MatpowerFileContent& content_;
  const std::string& file_;
  bool need_voltages_;
  PowerCase result_;
  std::unordered_set<std::string> bus_ids_;
  std::vector<Diagnostic> problems_;
};

}  // namespace

PowerCase readMatpowerCase(const MatpowerFileContent& content, const std::string& file, bool need_voltages) {
  return Reader(content, file, need_voltages).run();
}

}  // namespace cedplan::io::detail
