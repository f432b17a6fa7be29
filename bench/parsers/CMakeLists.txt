# Parse throughput of generated simulator logs and RCX downloads (Google Benchmark).
# Results and commands: docs/benchmarks.md, "## Parsers".
find_package(benchmark REQUIRED)
add_executable(bench_parsers parsers_bench.cpp)
target_link_libraries(bench_parsers PRIVATE preylab_parsers benchmark::benchmark)
preylab_warnings(bench_parsers)
