#pragma once
// The network diagram of the HTML report: buses by kind, lines labelled with pmax and their
// flow bounds, key lines and CED inverters (with σ, the line each enforces) highlighted, and
// optionally the critical cut of Theorem 3.1 (the shaded side V_C, the cut lines dashed).
// Layout: Boost.Graph's Kamada-Kawai spring layout started from a circle (deterministic), per
// connected component.
#include "cedplan/model/enum_names.hpp"
#include <optional>
#include <string>
#include <vector>

namespace cedplan {

enum class DiagramBusKind { Inverter, Storage, Load, Passive, Infinite };
template <>
struct EnumNames<DiagramBusKind> {
  static constexpr std::array<EnumName<DiagramBusKind>, 5> entries{{{DiagramBusKind::Inverter, "inverter"}, {DiagramBusKind::Storage, "storage"}, {DiagramBusKind::Load, "load"}, {DiagramBusKind::Passive, "passive"}, {DiagramBusKind::Infinite, "infinite"}}};
};

struct DiagramBus {
  std::string id;
  DiagramBusKind kind = DiagramBusKind::Inverter;
  bool ced = false;
  std::string sigma;  // CED: the bus at the other end of the line it enforces, σ(k)
  std::string ced_line;
  double gamma_max = 0.0;
};

struct DiagramLine {
  std::string id;
  std::string from;
  std::string to;
  double pmax = 0.0;
  std::optional<double> lb;  // flow bounds (Procedure 5.1 / LP) for the design's key set
  std::optional<double> ub;
  bool key = false;
  bool bounds_ok = true;
  std::optional<double> loading;  // worst-case |P| / pmax (audit): the line is coloured by it
};

// The colour of a loading (audit diagram): green below 0.5, amber below 0.8, orange below 1, red.
[[nodiscard]] const char* loadingColor(double loading);

struct DiagramCut {
  std::vector<std::string> buses;  // V_C
  std::vector<std::string> lines;  // the lines crossing the cut
  std::string caption;
};

struct NetworkDiagramSpec {
  std::string id;  // unique in the document
  std::string title;
  std::vector<DiagramBus> buses;
  std::vector<DiagramLine> lines;
  std::optional<DiagramCut> cut;
  bool label_lines = true;  // false: no line labels (a cut diagram's caption names its lines)
  double width = 900.0;
  double height = 440.0;
};

struct DiagramPoint {
  double x = 0.0;
  double y = 0.0;
};

// Bus positions in [0, 1] x [0, 1] (bus order), the same for the same buses and lines.
// One bus: the centre; two: a horizontal pair; lines naming unknown buses are ignored.
[[nodiscard]] std::vector<DiagramPoint> layoutBuses(const std::vector<DiagramBus>& buses,
                                                    const std::vector<DiagramLine>& lines);

// Kind of a bus from the network file's kind and range: storage can sink (pg_min < 0), a
// network bus with load is a load bus, one without is passive.
[[nodiscard]] DiagramBusKind diagramBusKind(const std::string& file_kind, double pg_min, double pl_max);

[[nodiscard]] std::string networkDiagramSvg(const NetworkDiagramSpec& spec);

}  // namespace cedplan
