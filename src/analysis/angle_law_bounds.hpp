#pragma once
#include <array>
// Private engine of BoundMethod::Kvl (docs/lp-method.md §4): the flow relaxation of `lp` plus
// the angle law — bus angles, θ = δ_from − δ_to on every line of a cycle, (θ, f/C) in the
// tangent hull of the sine arc over the line's angle domain — with the domains tightened to a
// fixpoint from the cohesive region: each line's flow bound gives its next angle domain
// [asin(lb/C), asin(ub/C)], Gauss-Seidel over the lines, until no domain shrinks.
//
// Every iterate bounds every cohesive state of the range (by induction from |θ| ≤ π/2), so a
// sweep cut short (a stop, the sweep limit) is valid, only looser. One CLP model per network,
// warm-started across lines, sweeps and key line sets.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

struct AngleLawBoundsEngine {
  AngleLawBoundsEngine(const Network& network, bool capacity_rows) : network(network), capacity_rows(capacity_rows) {}

  // Bounds of every line at the fixpoint (angle_domains filled); Infeasible when the relaxation
  // is empty, Stopped when `stop` asked before the last sweep's lines were bounded.
  [[nodiscard]] FlowBounds bounds(const KeyLineSet& key, const Progress& stop);

  // Theorem 5.1 with the angle-law bounds: true as soon as one sweep has every non-key line within
  // pmax; false when the fixpoint is reached (or the relaxation is empty) with one beyond.
  [[nodiscard]] bool isSatisficing(const KeyLineSet& key);

 private:
  enum class Outcome { Converged, Satisficing, Infeasible, Stopped };
  // Sweeps to the fixpoint; with `until_satisficing` returns as soon as a sweep certifies the set.
  Outcome tighten(const KeyLineSet& key, bool until_satisficing, const Progress& stop, std::string& why);
  [[nodiscard]] FlowRelaxation& relaxationFor(const KeyLineSet& key);
  [[nodiscard]] std::optional<double> bound(LineIndex line, int sense, std::string& why);

  struct Solved {
    bool valid = false;
    double value = 0.0;
    std::vector<double> state;  // FlowRelaxation::angleLawState() of that solution
  };
  std::vector<Solved> solved;  // per line and sense, within the current key set

  // Fixpoint domains of recent key sets: a later superset starts from them (relaxationFor).
  struct Known {
    KeyLineSet key;
    std::vector<AngleDomain> domains;  // per line
  };
  std::vector<Known> known;
  void remember(const KeyLineSet& key);

  const Network& network;
  bool capacity_rows;
  std::unique_ptr<FlowRelaxation> relaxation;
  std::vector<double> upper, lower;  // per line: the last bounds found in this key set's sweeps
  std::size_t sweeps_ = 0;           // sweeps of the last tighten()
  // Per line and sense (2l: max, 2l+1: min), the CLP basis its last solve ended on: the next
  // sweep (and the next key set) re-solves from there with the dual simplex.
  std::vector<std::vector<unsigned char>> bases;
  // The slot solved last for each sense (max, min) in this sweep: the next one of the same sense
  // starts from its basis in the first sweeps.
  std::array<std::size_t, 2> previous_slot{};
  bool cold_start = true;  // this key set starts from the cohesive region (no remembered subset)
};

}  // namespace cedplan
