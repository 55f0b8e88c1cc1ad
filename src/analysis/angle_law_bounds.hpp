#pragma once
// Private engine of BoundMethod::Kvl (docs/lp-method.md §5): the flow relaxation of `lp` plus
// the angle law — bus angles, θ = δ_from − δ_to on every line of a cycle, (θ, f/C) in the
// slabs of the sine arc over the line's angle domain — with the domains tightened to a
// fixpoint from the cohesive region: each line's flow bound gives its next angle domain
// [asin(lb/C), asin(ub/C)], until no domain shrinks.
//
// Every iterate bounds every cohesive state of the range (by induction from |θ| ≤ π/2), so a
// sweep cut short (a stop, the sweep limit) is valid, only looser.
//
// The lines are split into two fixed blocks (halves of the cycle lines in line order), each with
// its own CLP model: Gauss-Seidel within a block, the domains exchanged after every sweep (block
// Jacobi). The blocks run on two threads or one after the other; the results are the same.
#include <array>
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
  // threads: 2 runs the two blocks of a sweep in parallel, 1 one after the other.
  AngleLawBoundsEngine(const Network& network, bool capacity_rows, std::size_t threads);

  // Bounds of every line at the fixpoint (angle_domains filled); Infeasible when the relaxation
  // is empty, Stopped when `stop` asked before the last sweep's lines were bounded.
  [[nodiscard]] FlowBounds bounds(const KeyLineSet& key, const Progress& stop);

  // Theorem 5.1 with the angle-law bounds: true as soon as one sweep has every non-key line within
  // pmax; false when the fixpoint is reached (or the relaxation is empty) with one beyond.
  // `stopped` tells a false that only means `stop` asked before the answer was known.
  [[nodiscard]] bool isSatisficing(const KeyLineSet& key, const Progress& stop, bool& stopped);

  // 2: the blocks of a sweep in parallel; 1: one after the other (the results are the same).
  void setThreads(std::size_t count) { threads = count; }

 private:
  enum class Outcome { Converged, Satisficing, Infeasible, Stopped };
  static constexpr std::size_t kBlocks = 2;

  // One block: its model, the lines it bounds, and the slot it solved last for each sense.
  struct Block {
    std::unique_ptr<FlowRelaxation> relaxation;
    std::vector<std::size_t> lines;
    std::array<std::size_t, 2> previous_slot{};
    std::string why;  // the failing solve's message
  };
  // What one block's part of a sweep found.
  struct BlockSweep {
    Outcome outcome = Outcome::Converged;
    bool shrunk = false;
    bool all_within = true;
  };

  // Sweeps to the fixpoint; with `until_satisficing` returns as soon as a sweep certifies the set.
  Outcome tighten(const KeyLineSet& key, bool until_satisficing, const Progress& stop, std::string& why);
  BlockSweep sweepBlock(Block& block, bool until_satisficing, const Progress& stop);
  // Before the first sweep of a test: bound only the lines not yet known within, in the starting
  // model; true when all are within (the set passes with no sweep at all).
  Outcome checkUnknown(const Progress& stop);
  void prepare(const KeyLineSet& key);
  [[nodiscard]] std::optional<double> bound(Block& block, LineIndex line, int sense);

  struct Solved {
    bool valid = false;
    double value = 0.0;
    std::vector<double> state;  // FlowRelaxation::angleLawState() of that solution
  };
  std::vector<Solved> solved;  // per line and sense, within the current key set

  // Fixpoint domains of recent key sets: a later superset starts from them (prepare).
  // A line within pmax there is within in every superset's model (it only shrinks), so a
  // superset's test need not bound it again to know.
  struct Known {
    KeyLineSet key;
    std::vector<AngleDomain> domains;  // per line
    std::vector<char> within;          // per line: bounds within pmax at that fixpoint
  };
  std::vector<Known> known;
  void remember(const KeyLineSet& key);

  const Network& network;
  bool capacity_rows;
  std::size_t threads;
  std::array<Block, kBlocks> blocks;
  std::vector<double> upper, lower;  // per line: the last bounds found in this key set's sweeps
  std::vector<char> within;          // per line: its bounds within pmax (or a key line)
  std::size_t sweeps_ = 0;           // sweeps of the last tighten()
  // Per line and sense (2l: max, 2l+1: min), the CLP basis its last solve ended on: the next
  // sweep (and the next key set) re-solves from there with the dual simplex.
  std::vector<std::vector<unsigned char>> bases;
  bool cold_start = true;  // this key set starts from the cohesive region (no remembered subset)
};

}  // namespace cedplan
