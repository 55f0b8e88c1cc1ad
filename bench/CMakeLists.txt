# Simulation benchmarks (Google Benchmark, Debian package libbenchmark-dev).
find_package(benchmark REQUIRED)

add_executable(bench_simulation bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE cedplan::core benchmark::benchmark)
target_compile_options(bench_simulation PRIVATE -Wall -Wextra)
