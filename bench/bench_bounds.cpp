// Procedure 5.1 on a generated 10,000-line network with key lines (issue 4: < 5 ms).
#include <benchmark/benchmark.h>

#include <random>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/model/network_generator.hpp"

namespace {

using namespace cedplan;

// 9,000 buses: a random tree (8,999 lines) plus 1,001 chords = 10,000 lines. Every chord is a key
// line (so no cycle is key-free) and so is every 10th tree line.
struct Case {
  Network network;
  KeyLineSet key;
};

const Case& tenThousandLines() {
  static const Case c = [] {
    NetworkGeneratorOptions options;
    options.buses = 9000;
    options.extra_lines = 1001;
    options.infinite_bus = true;
    Network net = generateNetwork(options, 7, "bench");
    KeyLineSet key(net.numLines());
    for (std::size_t l = 0; l < net.numLines(); ++l)
      if (l >= 8999 || l % 10 == 0) key.insert(LineIndex{l});
    return Case{std::move(net), std::move(key)};
  }();
  return c;
}

void boundsBenchmark(benchmark::State& state, BoundMethod method) {
  const Case& c = tenThousandLines();
  FlowBoundEvaluator evaluator(c.network, method);
  std::size_t ok = 0;
  for (auto _ : state) {
    const FlowBounds bounds = evaluator.bounds(c.key);
    benchmark::DoNotOptimize(bounds.lines.data());
    ok += bounds.status == BoundsStatus::Ok ? 1 : 0;
  }
  state.counters["lines"] = static_cast<double>(c.network.numLines());
  state.counters["key_lines"] = static_cast<double>(c.key.size());
  state.counters["status_ok"] = static_cast<double>(ok) / static_cast<double>(state.iterations());
}

void BM_Procedure51_Faithful_10k(benchmark::State& state) { boundsBenchmark(state, BoundMethod::Faithful); }
void BM_Procedure51_Tightened_10k(benchmark::State& state) { boundsBenchmark(state, BoundMethod::Tightened); }

void BM_Theorem51Test_Faithful_10k(benchmark::State& state) {
  const Case& c = tenThousandLines();
  FlowBoundEvaluator evaluator(c.network, BoundMethod::Faithful);
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.isSatisficing(c.key));
}

}  // namespace

BENCHMARK(BM_Procedure51_Faithful_10k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Procedure51_Tightened_10k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Theorem51Test_Faithful_10k)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
