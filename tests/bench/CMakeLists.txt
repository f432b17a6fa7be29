# Short fixed-seed version of bench/validation (the validator's false alarms and power): the
# equal world is not contradicted, swapped strategy labels are. No timing here.
add_executable(preylab_validator_power_tests validator_power_test.cpp
  ${CMAKE_SOURCE_DIR}/bench/validation/pseudo_reality.cpp)
target_link_libraries(preylab_validator_power_tests PRIVATE preylab_sim preylab_parsers
  preylab_analysis GTest::gtest_main)
target_compile_definitions(preylab_validator_power_tests PRIVATE
  PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
preylab_warnings(preylab_validator_power_tests)
gtest_discover_tests(preylab_validator_power_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Short fixed-seed version of bench/validation/anytime_bench.cpp (a look after every lab session):
# the equal world is never contradicted, rotated labels are by the last look. No timing here.
add_executable(preylab_anytime_workflow_tests anytime_workflow_test.cpp
  ${CMAKE_SOURCE_DIR}/bench/validation/pseudo_reality.cpp)
target_link_libraries(preylab_anytime_workflow_tests PRIVATE preylab_sim preylab_parsers
  preylab_analysis GTest::gtest_main)
target_compile_definitions(preylab_anytime_workflow_tests PRIVATE
  PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
preylab_warnings(preylab_anytime_workflow_tests)
gtest_discover_tests(preylab_anytime_workflow_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
