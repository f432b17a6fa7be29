# Simulator benchmarks (docs/benchmarks.md, section Simulator). Build with
# -DCMAKE_BUILD_TYPE=Release for numbers worth reporting.
find_package(benchmark REQUIRED)
add_executable(preylab_bench_sim_scaling scaling_bench.cpp)
target_link_libraries(preylab_bench_sim_scaling PRIVATE preylab_sim benchmark::benchmark)
preylab_warnings(preylab_bench_sim_scaling)

# The full thesis campaign (1080 runs x 3600 s) timed end to end.
add_executable(preylab_bench_sim_campaign campaign_bench.cpp)
target_link_libraries(preylab_bench_sim_campaign PRIVATE preylab_sim)
preylab_warnings(preylab_bench_sim_campaign)
