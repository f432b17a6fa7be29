# Benchmarks of the analysis pipeline (analysis). End-to-end CLI timings and the R peer:
# run_bench.sh. Results: docs/benchmarks.md, "Analysis and validation".
find_package(benchmark REQUIRED)
add_executable(bench_analysis bench_analysis.cpp)
target_include_directories(bench_analysis PRIVATE ${CMAKE_SOURCE_DIR}/tests/analysis)
target_link_libraries(bench_analysis PRIVATE preylab_analysis benchmark::benchmark)
preylab_warnings(bench_analysis)
