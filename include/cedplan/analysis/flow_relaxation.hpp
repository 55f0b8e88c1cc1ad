#pragma once
#include "cedplan/analysis/angle_domain.hpp"
#include "cedplan/model/enum_names.hpp"
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "cedplan/model/ids.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

// Outcome of one linear program, named after what it means for the flow bound.
enum class LpStatus {
  Optimal,
  Unbounded,   // the flow has no finite bound (e.g. an infinite bus with no key line between)
  Infeasible,  // the range admits no balanced operating point: an input problem
  Failed,      // the solver gave up; the message says how
};

template <>
struct EnumNames<LpStatus> {
  static constexpr std::array<EnumName<LpStatus>, 4> entries{{{LpStatus::Optimal, "optimal"}, {LpStatus::Unbounded, "unbounded"}, {LpStatus::Infeasible, "infeasible"}, {LpStatus::Failed, "failed"}}};
};

// The LP could not be solved (CLP gave up, or the range admits no balanced operating point);
// the message names the failing call.
class LpSolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One term of a linear objective over the relaxation's columns: the net injection
// P_G - P_L of a bus, or the flow of a line in its from -> to direction.
struct RelaxationTerm {
  enum class Column { Injection, Flow };
  Column column = Column::Flow;
  std::size_t index = 0;  // bus index (Injection) or line index (Flow)
  double coefficient = 0.0;
};

// Optimum of a linear objective; the solution stays readable until the next solve.
struct RelaxationOptimum {
  LpStatus status = LpStatus::Failed;
  double value = 0.0;   // objective value; +-inf when Unbounded
  std::string message;  // solver detail when not Optimal
};

// An extreme operating point of the flow relaxation.
struct FlowExtreme {
  LpStatus status = LpStatus::Failed;
  std::string message;        // solver detail when not Optimal
  double value = 0.0;         // optimal objective (the flow bound); +-inf when Unbounded
  Injections point;           // a range point attaining it: P_Ref (= P_G) and P0_L per bus
  std::vector<double> flows;  // relaxation flows per line (physical flows on a tree)
};

struct FlowRelaxationOptions {
  bool capacity_rows = true;   // |P| <= B*V*V on every line (always physically true)
  double capacity_scale = 1.0; // rows read |P| <= scale*B*V*V; > 1 only to find range points
                               // whose demand exceeds what a line can carry (stress scenarios)
  std::optional<double> grid_limit;  // |injection of the infinite bus| <= this (none: unbounded)
  // The angle law (docs/lp-method.md §4): bus angles δ, θ = δ_from − δ_to on every line of a
  // cycle, and (θ, f/C) within the tangent hull of the sine arc over the line's AngleDomain.
  bool angle_law = false;
  std::vector<AngleDomain> angle_domains;  // per line; empty: the cohesive region everywhere
};

// The flow relaxation of SPEC §5: line flows subject to Kirchhoff's current law at every bus,
// the range box (Definition 5.1) and |P| <= pmax on key lines. One CLP model, warm-started
// across solves: a new objective or a new key line set (column bounds only) starts from the
// last optimal basis. The network must outlive the relaxation.
class FlowRelaxation {
 public:
  FlowRelaxation(const Network& network, const KeyLineSet& key, FlowRelaxationOptions options = {});
  ~FlowRelaxation();
  FlowRelaxation(const FlowRelaxation&) = delete;
  FlowRelaxation& operator=(const FlowRelaxation&) = delete;

  // Largest (sense = +1) or smallest (sense = -1) flow on `line` in its from -> to direction.
  [[nodiscard]] FlowExtreme extremeFlow(LineIndex line, int sense);

  // Maximize (sense = +1) or minimize (sense = -1) sum(coefficient * column). Terms on the
  // same column add up. Never throws; the status says what happened.
  [[nodiscard]] RelaxationOptimum optimize(std::span<const RelaxationTerm> objective, int sense);
  // The same, started from `basis` (a CLP status array; empty: from the last basis), which is
  // then replaced by the final one. For the angle-law fixpoint: `Dual` re-solves an objective
  // from the basis it ended on before, after bounds tightened (still dual feasible, few
  // pivots); `Primal` starts a new objective from the basis of a similar one.
  enum class WarmStart { Dual, Primal };
  [[nodiscard]] RelaxationOptimum optimizeFrom(std::span<const RelaxationTerm> objective, int sense,
                                               std::vector<unsigned char>& basis, WarmStart start = WarmStart::Dual);

  // Replaces the key line set: |P| <= pmax on exactly these lines (with the capacity rows,
  // if on, everywhere). Keeps the basis, so the next solve is warm-started.
  void setKeyLines(const KeyLineSet& key);
  // |P| <= limit on this line from now on (until the next setKeyLines), when below its current
  // limit: a witness search keeps a state's overloaded lines further inside. Keeps the basis.
  void narrowFlowLimit(LineIndex line, double limit);

  // With the angle law: the domain of a line's angle, its cuts and |f| <= C sin(bound) follow
  // it (a bridge only gets the flow limits: its angle is free). Keeps the basis.
  void setAngleDomain(LineIndex line, AngleDomain domain);
  [[nodiscard]] AngleDomain angleDomain(LineIndex line) const;
  // True for the lines with angle rows (on a cycle), when the angle law is on.
  [[nodiscard]] bool hasAngleRow(LineIndex line) const;

  // The angle-law part of the last solution: (θ, f) of every line with an angle row, in line
  // order. admits() says whether such a state still satisfies the current domains, flow limits
  // and cuts (within `tolerance`, as a share of C): then that solution is still optimal for its
  // objective, the feasible set having only shrunk since.
  [[nodiscard]] std::vector<double> angleLawState() const;
  [[nodiscard]] bool admits(std::span<const double> state, double tolerance) const;

  // Solution of the last Optimal solve: flows per line (from -> to), net injections per bus.
  [[nodiscard]] std::span<const double> flows() const;
  [[nodiscard]] std::span<const double> injections() const;

  [[nodiscard]] const FlowRelaxationOptions& options() const { return options_; }

 private:
  struct Model;
  RelaxationOptimum solve(std::span<const RelaxationTerm> objective, int sense, std::vector<unsigned char>* basis,
                          WarmStart start);
  void applyFlowBounds(std::size_t line);
  void applyCuts(std::size_t line);

  const Network& network_;
  FlowRelaxationOptions options_;
  std::unique_ptr<Model> model_;
};

}  // namespace cedplan
