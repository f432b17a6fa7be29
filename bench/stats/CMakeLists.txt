# Benchmarks of stats/ (results: docs/benchmarks.md, "Statistics").
find_package(benchmark REQUIRED)
add_executable(preylab_stats_bench stats_bench.cpp)
target_link_libraries(preylab_stats_bench PRIVATE preylab_stats benchmark::benchmark)
preylab_warnings(preylab_stats_bench)

# One paired permutation test on a two-column CSV, timed, for the side-by-side with R coin and
# SciPy (compare_peers.sh): prints "p_value seconds".
add_executable(preylab_stats_time_permutation time_permutation.cpp)
target_link_libraries(preylab_stats_time_permutation PRIVATE preylab_stats preylab_core)
preylab_warnings(preylab_stats_time_permutation)
