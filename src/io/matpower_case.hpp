#pragma once
// A power-flow case in MATPOWER's terms (buses, generators, branches on one MVA base), read
// from a MATPOWER file or assembled from CIGRE tables. Every row keeps where it came from,
// so that conversion problems point at the source.
#include <string>
#include <vector>

namespace cedplan::io::detail {

struct SourceRow {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key;  // how the row is named in messages, e.g. "mpc.branch(12,:)"
};

enum class CaseBusType { Load = 1, Generator = 2, Reference = 3, Isolated = 4 };

struct CaseBus {
  std::string id;
  CaseBusType type = CaseBusType::Load;
  double pd_mw = 0.0;
  double vm_pu = 1.0;
  SourceRow source;
};

struct CaseGenerator {
  std::string bus;
  double pmin_mw = 0.0;
  double pmax_mw = 0.0;
  bool in_service = true;
  SourceRow source;
};

struct CaseBranch {
  std::string from;
  std::string to;
  double x_pu = 0.0;         // series reactance on the case's base
  double rate_a_mva = 0.0;   // 0 = unlimited (MATPOWER convention)
  double tap_ratio = 0.0;    // 0 = no transformer (ratio 1)
  double shift_deg = 0.0;
  bool in_service = true;
  std::string kind = "branch";  // "branch", "line", "transformer": used in messages
  SourceRow source;
};

struct PowerCase {
  std::string name;
  double base_mva = 100.0;
  std::vector<CaseBus> buses;
  std::vector<CaseGenerator> generators;
  std::vector<CaseBranch> branches;
  std::vector<std::string> provenance;  // header lines: source, unit conversions applied
};

}  // namespace cedplan::io::detail
