# Simulation benchmarks (Google Benchmark, Debian package libbenchmark-dev).
find_package(benchmark REQUIRED)

add_executable(bench_simulation bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE cedplan::core benchmark::benchmark)
target_compile_options(bench_simulation PRIVATE -Wall -Wextra)

# Procedure 5.1 at scale.
add_executable(bench_bounds bench_bounds.cpp)
target_link_libraries(bench_bounds PRIVATE cedplan::core benchmark::benchmark)
target_compile_options(bench_bounds PRIVATE -Wall -Wextra)
