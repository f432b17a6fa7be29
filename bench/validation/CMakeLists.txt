# The validator's false-alarm rate and power on pseudo-realities (docs/benchmarks.md, section
# "Validator: false alarms and power"). Driver: run_validation_bench.sh. The short fixed-seed
# version is the ctest tests/bench/validator_power_test.cpp (it compiles pseudo_reality.cpp
# itself, so it builds without the benchmarks).
find_package(CLI11 REQUIRED)
add_executable(preylab_bench_validation validation_bench.cpp pseudo_reality.cpp)
target_link_libraries(preylab_bench_validation PRIVATE preylab_sim preylab_parsers preylab_analysis
  CLI11::CLI11)
target_compile_definitions(preylab_bench_validation PRIVATE PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
preylab_warnings(preylab_bench_validation)

# The validator across lab sessions (docs/benchmarks.md, "Validator across lab sessions (anytime
# design)"): a look after every session. Driver: run_anytime_bench.sh. Short fixed-seed version:
# tests/bench/anytime_workflow_test.cpp.
add_executable(preylab_bench_anytime anytime_bench.cpp pseudo_reality.cpp)
target_link_libraries(preylab_bench_anytime PRIVATE preylab_sim preylab_parsers preylab_analysis
  CLI11::CLI11)
target_compile_definitions(preylab_bench_anytime PRIVATE PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
preylab_warnings(preylab_bench_anytime)
