// Equilibria and the slowest mode at scale (issue 13 item 1): the generated meshes of
// bench/issue13-networks.sh (1,000 / 3,000 / 10,000 buses, in $CEDPLAN_BENCH_DIR, default
// /tmp/issue13), each at the steady state after the load step of its scenario 'load-step':
//   findEquilibrium          damped Newton, sparse Cholesky (Eigen SimplicialLLT, AMD) per
//                            iteration (the meshes are lossless plain droop)
//   findEquilibriumLU        the same with the sparse LU (Eigen SparseLU, COLAMD) of every
//                            network's path, for comparison
//   fastestSlowestDecayRate  Theorem 3.2 at zero angles: shift-invert Lanczos, one sparse LU
//   slowestDecayRate         the same at the steady state (an equilibrium first)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <string>
#include <variant>

#include "cedplan/io/network_loader.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/slowest_mode.hpp"

namespace {

using namespace cedplan;

const Network& mesh(long buses) {
  static std::map<long, Network> loaded;
  if (const auto it = loaded.find(buses); it != loaded.end()) return it->second;
  const char* dir = std::getenv("CEDPLAN_BENCH_DIR");
  const std::string path = std::string(dir != nullptr ? dir : "/tmp/issue13") + "/mesh" + std::to_string(buses) + "-1.yaml";
  // The 3,000-bus file's scenario has two P_Ref 2 % above their pg_max (cedplan's
  // --allow-outside-range, as in docs/performance.md's simulate command).
  LoadResult r = readNetworkFile(path, {}, OutsideRange::Allow);
  if (!r.ok()) return loaded.emplace(buses, loadNetwork(path)).first->second;  // throws its diagnostics
  return loaded.emplace(buses, std::get<Network>(std::move(r.value))).first->second;
}

Injections afterStep(const Network& net) {
  const Scenario& s = net.scenarios().front();
  return inputsAt(s, net.numBuses(), s.duration);
}

void findEquilibriumBy(benchmark::State& state, NewtonFactorization factorization) {
  const Network& net = mesh(state.range(0));
  const Injections x = afterStep(net);
  int iterations = 0;
  for (auto _ : state) {
    const Equilibrium eq = findEquilibrium(net, {}, x, factorization);
    if (!eq.converged()) state.SkipWithError(eq.message.c_str());
    iterations = eq.iterations;
    benchmark::DoNotOptimize(eq);
  }
  state.counters["newton_iterations"] = iterations;
}

void BM_FindEquilibrium(benchmark::State& state) { findEquilibriumBy(state, NewtonFactorization::Automatic); }
void BM_FindEquilibriumLU(benchmark::State& state) { findEquilibriumBy(state, NewtonFactorization::SparseLU); }

void BM_FastestSlowestDecayRate(benchmark::State& state) {
  const Network& net = mesh(state.range(0));
  double rate = 0.0;
  for (auto _ : state) {
    const auto r = fastestSlowestDecayRate(net);
    if (!r) state.SkipWithError("no rate");
    rate = r.value_or(0.0);
  }
  state.counters["rate_per_s"] = rate;
}

void BM_SlowestDecayRate(benchmark::State& state) {
  const Network& net = mesh(state.range(0));
  const Injections x = afterStep(net);
  double rate = 0.0;
  for (auto _ : state) {
    const auto r = slowestDecayRate(net, x);
    if (!r) state.SkipWithError("no rate");
    rate = r.value_or(0.0);
  }
  state.counters["rate_per_s"] = rate;
}

}  // namespace

BENCHMARK(BM_FindEquilibrium)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FindEquilibriumLU)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastestSlowestDecayRate)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SlowestDecayRate)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
