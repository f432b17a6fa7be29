# Import benchmark: generate_simlogs writes N synthetic simulator logs; run_import_bench.sh
# times `preylab import` of all of them (results: docs/benchmarks.md, "Study store and import").
add_executable(generate_simlogs generate_simlogs.cpp)
target_link_libraries(generate_simlogs PRIVATE preylab_parsers preylab_core)
preylab_warnings(generate_simlogs)
