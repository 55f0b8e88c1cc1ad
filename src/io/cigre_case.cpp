#include "io/cigre_case.hpp"

#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include "io/cigre_csv.hpp"
#include "io/matpower_number_text.hpp"

namespace cedplan::io::detail {

namespace {

const double kSqrt3 = std::sqrt(3.0);

class CigreReader {
 public:
  CigreReader(const std::filesystem::path& dir, const CigreImportOptions& options) : dir_(dir), opt_(options) {}

  PowerCase run() {
    result_.base_mva = opt_.base_mva;
    readBuses();
    readSwitches();
    readExternalGrid();
    readLoads();
    readLines();
    readTransformers();
    readDer();
    if (problems_.empty()) addExternalGridGeneration();
    if (!problems_.empty()) throw InputError(std::move(problems_));
    return std::move(result_);
  }

 private:
  CsvTable table(const char* name) { return readCsvTable(dir_ / name, opt_.common.limits.max_bytes); }

  SourceRow source(const CsvTable& t, const CsvRow& row, const std::string& what) const {
    return {t.file(), row.line, 1, std::filesystem::path(t.file()).filename().string() + " '" + what + "'"};
  }

  // The bus a name denotes after closed couplers are merged; nullopt (and a problem) when unknown.
  std::optional<std::size_t> busOf(const CsvTable& t, const CsvRow& row, std::size_t column) {
    const std::string name = t.text(row, column);
    const auto it = bus_by_name_.find(name);
    if (it == bus_by_name_.end()) {
      problems_.push_back(t.at(row, column, "bus '" + name + "' is not in buses.csv", name, "a bus of buses.csv"));
      return std::nullopt;
    }
    return find(it->second);
  }

  std::size_t find(std::size_t b) {
    while (parent_[b] != b) b = parent_[b] = parent_[parent_[b]];
    return b;
  }

  void readBuses() {
    const CsvTable t = table("buses.csv");
    const auto bus = t.column("bus", problems_);
    const auto kv = t.column("vn_kv", problems_);
    if (!bus || !kv) return;
    for (const CsvRow& row : t.rows()) {
      const std::string name = t.text(row, *bus);
      const auto vn = t.number(row, *kv, name + ".vn_kv", problems_);
      if (vn && !(*vn > 0.0)) problems_.push_back(t.at(row, *kv, "vn_kv = " + numberText(*vn), name, "vn_kv > 0"));
      if (!bus_by_name_.try_emplace(name, names_.size()).second) {
        problems_.push_back(t.at(row, *bus, "bus '" + name + "' appears twice", name, "unique bus names"));
        continue;
      }
      names_.push_back(name);
      kv_.push_back(vn.value_or(1.0));
      rows_.push_back(source(t, row, name));
    }
    parent_.resize(names_.size());
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  // Closed bus-bus couplers join two buses into one; open line/trafo switches open their branch.
  void readSwitches() {
    const CsvTable t = table("switches.csv");
    const auto bus = t.column("bus", problems_);
    const auto type = t.column("element_type", problems_);
    const auto element = t.column("element", problems_);
    const auto closed = t.column("closed", problems_);
    if (!bus || !type || !element || !closed) return;
    for (const CsvRow& row : t.rows()) {
      const std::string state = t.text(row, *closed);
      if (state != "true" && state != "false") {
        problems_.push_back(t.at(row, *closed, "closed = '" + state + "'", "closed", "true or false"));
        continue;
      }
      const std::string kind = t.text(row, *type);
      if (kind == "bus" && state == "true") {
        const auto a = busOf(t, row, *bus);
        const auto b = busOf(t, row, *element);
        if (!a || !b) continue;
        if (kv_[*a] != kv_[*b]) {
          problems_.push_back(t.at(row, *element, "bus coupler between different voltage levels", t.text(row, *element),
                                   "buses of equal vn_kv"));
          continue;
        }
        const std::size_t keep = std::min(*a, *b);
        parent_[std::max(*a, *b)] = keep;
        result_.provenance.push_back("closed bus coupler: bus " + names_[std::max(*a, *b)] + " merged into bus " +
                                     names_[keep]);
      } else if ((kind == "line" || kind == "trafo") && state == "false") {
        open_.insert(t.text(row, *element));
      } else if (kind != "bus" && kind != "line" && kind != "trafo") {
        problems_.push_back(t.at(row, *type, "element_type = '" + kind + "'", "element_type", "bus, line or trafo"));
      }
    }
    for (std::size_t b = 0; b < names_.size(); ++b) {
      if (find(b) != b) continue;
      index_[b] = result_.buses.size();
      CaseBus cb;
      cb.id = names_[b];
      cb.source = rows_[b];
      result_.buses.push_back(std::move(cb));
    }
  }

  CaseBus* caseBus(std::size_t raw) {
    const auto it = index_.find(find(raw));
    return it == index_.end() ? nullptr : &result_.buses[it->second];
  }

  void readExternalGrid() {
    const CsvTable t = table("ext_grid.csv");
    const auto bus = t.column("bus", problems_);
    if (!bus) return;
    if (t.rows().size() != 1) {
      problems_.push_back({t.file(), 0, 0, std::to_string(t.rows().size()) + " external grids", "", "exactly one"});
      return;
    }
    const auto b = busOf(t, t.rows().front(), *bus);
    if (!b) return;
    grid_bus_ = *b;
    caseBus(*b)->type = CaseBusType::Reference;
  }

  void readLoads() {
    const CsvTable t = table("loads.csv");
    const auto bus = t.column("bus", problems_);
    const auto p = t.column("p_mw", problems_);
    if (!bus || !p) return;
    for (const CsvRow& row : t.rows()) {
      const auto b = busOf(t, row, *bus);
      const auto value = t.number(row, *p, "p_mw", problems_);
      if (b && value) caseBus(*b)->pd_mw += *value;
    }
  }

  void readLines() {
    const CsvTable t = table("lines.csv");
    const auto name = t.column("line", problems_);
    const auto from = t.column("from_bus", problems_);
    const auto to = t.column("to_bus", problems_);
    const auto length = t.column("length_km", problems_);
    const auto x = t.column("x_ohm_per_km", problems_);
    const auto imax = t.column("max_i_ka", problems_);
    if (!name || !from || !to || !length || !x || !imax) return;
    for (const CsvRow& row : t.rows()) {
      const std::string id = t.text(row, *name);
      const auto f = busOf(t, row, *from);
      const auto k = busOf(t, row, *to);
      const auto km = t.number(row, *length, id + ".length_km", problems_);
      const auto ohm = t.number(row, *x, id + ".x_ohm_per_km", problems_);
      const auto ka = t.number(row, *imax, id + ".max_i_ka", problems_);
      if (!f || !k || !km || !ohm || !ka) continue;
      if (kv_[*f] != kv_[*k]) {
        problems_.push_back(t.at(row, *to, "line between different voltage levels", id, "equal vn_kv at both ends"));
        continue;
      }
      const double kv = kv_[*f];
      const double z_base = kv * kv / opt_.base_mva;
      CaseBranch br;
      br.from = names_[find(*f)];
      br.to = names_[find(*k)];
      br.x_pu = *ohm * *km / z_base;
      br.rate_a_mva = kSqrt3 * kv * *ka;
      br.in_service = !open_.contains(id);
      br.kind = "line";
      br.source = source(t, row, id);
      result_.branches.push_back(std::move(br));
    }
    result_.provenance.push_back("lines: x = x_ohm_per_km*length_km / Z_base, Z_base = vn_kv^2/S_base; rating "
                                 "(rateA) = sqrt(3)*vn_kv*max_i_ka MVA; open switches (switches.csv) open their line");
  }

  void readTransformers() {
    const CsvTable t = table("transformers.csv");
    const auto name = t.column("trafo", problems_);
    const auto hv = t.column("hv_bus", problems_);
    const auto lv = t.column("lv_bus", problems_);
    const auto sn = t.column("sn_mva", problems_);
    const auto vhv = t.column("vn_hv_kv", problems_);
    const auto vlv = t.column("vn_lv_kv", problems_);
    const auto vk = t.column("vk_percent", problems_);
    const auto vkr = t.column("vkr_percent", problems_);
    const auto shift = t.column("shift_degree", problems_);
    if (!name || !hv || !lv || !sn || !vhv || !vlv || !vk || !vkr || !shift) return;
    for (const CsvRow& row : t.rows()) {
      const std::string id = t.text(row, *name);
      const auto h = busOf(t, row, *hv);
      const auto l = busOf(t, row, *lv);
      const auto s = t.number(row, *sn, id + ".sn_mva", problems_);
      const auto uh = t.number(row, *vhv, id + ".vn_hv_kv", problems_);
      const auto ul = t.number(row, *vlv, id + ".vn_lv_kv", problems_);
      const auto z = t.number(row, *vk, id + ".vk_percent", problems_);
      const auto r = t.number(row, *vkr, id + ".vkr_percent", problems_);
      const auto deg = t.number(row, *shift, id + ".shift_degree", problems_);
      if (!h || !l || !s || !uh || !ul || !z || !r || !deg) continue;
      if (!(*s > 0.0 && *z > *r && *r >= 0.0 && *uh > 0.0 && *ul > 0.0)) {
        problems_.push_back(t.at(row, *vk, "transformer data out of range", id,
                                 "sn_mva > 0, vn_hv_kv > 0, vn_lv_kv > 0, vk_percent > vkr_percent >= 0"));
        continue;
      }
      const double z_pu = *z / 100.0 * opt_.base_mva / *s;
      const double r_pu = *r / 100.0 * opt_.base_mva / *s;
      CaseBranch br;
      br.from = names_[find(*h)];
      br.to = names_[find(*l)];
      br.x_pu = std::sqrt(z_pu * z_pu - r_pu * r_pu);
      br.rate_a_mva = *s;
      br.tap_ratio = (*uh / kv_[*h]) / (*ul / kv_[*l]);  // off-nominal ratio; 1 when rated = bus voltages
      br.shift_deg = *deg;
      br.in_service = !open_.contains(id);
      br.kind = "transformer";
      br.source = source(t, row, id);
      result_.branches.push_back(std::move(br));
    }
    result_.provenance.push_back("transformers: x = sqrt(vk^2 - vkr^2)/100 * S_base/sn_mva, rating (rateA) = sn_mva, "
                                 "ratio = (vn_hv_kv/vn of hv bus)/(vn_lv_kv/vn of lv bus)");
  }

  void readDer() {
    if (!std::filesystem::exists(dir_ / "der.csv")) return;
    if (opt_.der == CigreDerVariant::None) {
      result_.provenance.push_back("DER: none (--der none)");
      return;
    }
    const CsvTable t = table("der.csv");
    const auto name = t.column("der", problems_);
    const auto bus = t.column("bus", problems_);
    const auto element = t.column("element", problems_);
    const auto variant = t.column("included_in_variant", problems_);
    const auto p = t.column("p_mw", problems_);
    const auto pmax = t.column("max_p_mw", problems_);
    const auto pmin = t.column("min_p_mw", problems_);
    if (!name || !bus || !element || !variant || !p || !pmax || !pmin) return;
    const std::string wanted = toString(opt_.der);
    std::size_t taken = 0;
    for (const CsvRow& row : t.rows()) {
      const std::string variants = ";" + t.text(row, *variant) + ";";
      if (variants.find(";" + wanted + ";") == std::string::npos) continue;
      const std::string id = t.text(row, *name);
      const auto b = busOf(t, row, *bus);
      if (!b) continue;
      CaseGenerator gen;
      gen.bus = names_[find(*b)];
      gen.source = source(t, row, id);
      const std::string kind = t.text(row, *element);
      if (kind == "static_generator") {
        const auto value = t.number(row, *p, id + ".p_mw", problems_);
        if (!value) continue;
        gen.pmin_mw = 0.0;  // curtailable down to zero
        gen.pmax_mw = *value;
      } else if (kind == "storage") {  // p > 0 charges: generation = -p in [-max_p_mw, -min_p_mw]
        const auto hi = t.number(row, *pmax, id + ".max_p_mw", problems_);
        const auto lo = t.number(row, *pmin, id + ".min_p_mw", problems_);
        if (!hi || !lo) continue;
        gen.pmin_mw = -*hi;
        gen.pmax_mw = -*lo;
      } else {
        problems_.push_back(t.at(row, *element, "element = '" + kind + "'", id, "static_generator or storage"));
        continue;
      }
      result_.generators.push_back(std::move(gen));
      ++taken;
    }
    result_.provenance.push_back("DER of variant '" + wanted + "' (" + std::to_string(taken) +
                                 " units) as generators: static generators [0, p_mw], storage [-max_p_mw, -min_p_mw]");
  }

  // Without --slack-as-infinite the external grid is an inverter that can exchange what its
  // branches can carry: +-(sum of their ratings).
  void addExternalGridGeneration() {
    if (opt_.common.slack_as_infinite || !grid_bus_) return;
    const std::string& grid = names_[find(*grid_bus_)];
    double rating = 0.0;
    for (const CaseBranch& br : result_.branches) {
      if ((br.in_service || opt_.common.include_out_of_service) && (br.from == grid || br.to == grid)) {
        rating += br.rate_a_mva;
      }
    }
    result_.generators.push_back({grid, -rating, rating, true, caseBus(*grid_bus_)->source});
    result_.provenance.push_back("external grid at bus " + grid + " -> inverter with range +-" + numberText(rating) +
                                 " MW (sum of the ratings of its branches; --slack-as-infinite makes it infinite)");
  }

  std::filesystem::path dir_;
  const CigreImportOptions& opt_;
  PowerCase result_;
  std::vector<Diagnostic> problems_;
  std::vector<std::string> names_;
  std::vector<double> kv_;
  std::vector<SourceRow> rows_;
  std::vector<std::size_t> parent_;
  std::map<std::string, std::size_t> bus_by_name_;
  std::map<std::size_t, std::size_t> index_;  // representative raw bus -> position in result_.buses
  std::set<std::string> open_;
  std::optional<std::size_t> grid_bus_;
};

}  // namespace

PowerCase readCigreCase(const std::filesystem::path& directory, const CigreImportOptions& options) {
  return CigreReader(directory, options).run();
}

}  // namespace cedplan::io::detail
