# Simulation benchmarks (Google Benchmark, Debian package libbenchmark-dev).
find_package(benchmark REQUIRED)

add_executable(bench_simulation bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE cedplan::core benchmark::benchmark)
target_compile_options(bench_simulation PRIVATE -Wall -Wextra)

# Procedure 5.1 at scale.
add_executable(bench_bounds bench_bounds.cpp)
target_link_libraries(bench_bounds PRIVATE cedplan::core benchmark::benchmark)
target_compile_options(bench_bounds PRIVATE -Wall -Wextra)

# Loading a 10,000-bus file, whole and by stage (issue 13); the stages are private io headers.
add_executable(bench_loading bench_loading.cpp)
target_link_libraries(bench_loading PRIVATE cedplan::core benchmark::benchmark)
target_compile_options(bench_loading PRIVATE -Wall -Wextra)

# Equilibria and the slowest mode on 1k / 3k / 10k-bus meshes (issue 13).
add_executable(bench_equilibrium bench_equilibrium.cpp)
target_link_libraries(bench_equilibrium PRIVATE cedplan::core benchmark::benchmark)
target_compile_options(bench_equilibrium PRIVATE -Wall -Wextra)
