// Loading benchmarks (issue 13 item 3): a generated 10,000-bus mesh file (bench/issue13-networks.sh,
// path in $CEDPLAN_BENCH_NETWORK, default /tmp/issue13/mesh10000-1.yaml) read by parseNetwork, and
// each of its stages on its own: text checks, YAML events to the located tree, the path index
// (and the .nan/.inf check), the JSON-schema check, the network builder, checkNetwork.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "cedplan/io/network_loader.hpp"
#include "cedplan/model/validation.hpp"
#include "io/located_document.hpp"
#include "io/network_builder.hpp"
#include "io/schema_validation.hpp"
#include "io/text_checks.hpp"
#include "io/yaml_tree.hpp"

namespace {

using namespace cedplan;

const std::string& networkText() {
  static const std::string text = [] {
    const char* path = std::getenv("CEDPLAN_BENCH_NETWORK");
    std::ifstream in(path != nullptr ? path : "/tmp/issue13/mesh10000-1.yaml");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}

void BM_ParseNetwork(benchmark::State& state) {
  const std::string& text = networkText();
  if (text.empty()) state.SkipWithError("no network file: run bench/issue13-networks.sh");
  for (auto _ : state) {
    // The generated scenario puts a few inputs just outside their range: allowed, as warnings.
    LoadResult result = parseNetwork(text, "bench.yaml", {}, OutsideRange::Allow);
    if (!result.ok()) state.SkipWithError("the network file has problems");
    benchmark::DoNotOptimize(result);
  }
  state.counters["bytes"] = static_cast<double>(text.size());
}

void BM_Stage_TextChecks(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(io::detail::checkText(networkText(), 1u << 30));
}

void BM_Stage_YamlTree(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(io::detail::parseYamlTree(networkText()));
}

void BM_Stage_LocatedDocument(benchmark::State& state) {
  const io::detail::YamlTree tree = io::detail::parseYamlTree(networkText());
  for (auto _ : state) benchmark::DoNotOptimize(io::detail::locateDocument(tree));
}

void BM_Stage_Schema(benchmark::State& state) {
  const io::detail::LocatedDocument document = io::detail::locateDocument(io::detail::parseYamlTree(networkText()));
  for (auto _ : state) benchmark::DoNotOptimize(io::detail::validateAgainstSchema(document));
}

void BM_Stage_BuildNetwork(benchmark::State& state) {
  const io::detail::LocatedDocument document = io::detail::locateDocument(io::detail::parseYamlTree(networkText()));
  for (auto _ : state) benchmark::DoNotOptimize(io::detail::buildNetwork(document));
}

void BM_Stage_CheckNetwork(benchmark::State& state) {
  const io::detail::LocatedDocument document = io::detail::locateDocument(io::detail::parseYamlTree(networkText()));
  const io::detail::BuiltNetwork built = io::detail::buildNetwork(document);
  for (auto _ : state) benchmark::DoNotOptimize(checkNetwork(*built.network));
}

}  // namespace

BENCHMARK(BM_ParseNetwork)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stage_TextChecks)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stage_YamlTree)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stage_LocatedDocument)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stage_Schema)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stage_BuildNetwork)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stage_CheckNetwork)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
