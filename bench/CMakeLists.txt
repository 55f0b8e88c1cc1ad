# Simulation benchmarks (Google Benchmark, Debian package libbenchmark-dev).
find_package(benchmark REQUIRED)

# bench_simulation: simulation; bench_bounds: Procedure 5.1 at scale; bench_loading: loading a
# 10,000-bus file, whole and by stage (issue 13; the stages are private io headers);
# bench_equilibrium: equilibria and the slowest mode on 1k / 3k / 10k-bus meshes (issue 13).
foreach(bench bench_simulation bench_bounds bench_loading bench_equilibrium)
  add_executable(${bench} ${bench}.cpp)
  target_link_libraries(${bench} PRIVATE cedplan::core benchmark::benchmark)
  target_compile_options(${bench} PRIVATE -Wall -Wextra)
endforeach()
