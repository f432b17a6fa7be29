# Short fixed-seed versions of the bench/validation benchmarks on their pseudo realities (the
# emulated lab runs of bench/validation/pseudo_reality.cpp). No timing here.
function(preylab_pseudo_reality_test name source)
  add_executable(${name} ${source} ${CMAKE_SOURCE_DIR}/bench/validation/pseudo_reality.cpp)
  target_link_libraries(${name} PRIVATE preylab_sim preylab_parsers preylab_analysis
    GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  preylab_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# The validator's false alarms and power: the equal world is not contradicted, swapped strategy
# labels are.
preylab_pseudo_reality_test(preylab_validator_power_tests validator_power_test.cpp)

# A look after every lab session (bench/validation/anytime_bench.cpp): the equal world is never
# contradicted, rotated labels are by the last look.
preylab_pseudo_reality_test(preylab_anytime_workflow_tests anytime_workflow_test.cpp)
