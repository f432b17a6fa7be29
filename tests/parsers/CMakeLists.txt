# Parser tests: round trips of all five formats, every corruption kind, format detection and
# load_inputs over small fixtures (tests/parsers/fixtures/, inline strings and temp folders).
add_executable(preylab_parsers_tests
  corruption_test.cpp
  detect_format_test.cpp
  fuzz_regression_test.cpp
  load_inputs_test.cpp
  round_trip_test.cpp
  rules_mutation_test.cpp
)
target_link_libraries(preylab_parsers_tests PRIVATE preylab_parsers GTest::gtest_main)
target_compile_definitions(preylab_parsers_tests PRIVATE
  PREYLAB_PARSERS_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
preylab_warnings(preylab_parsers_tests)
gtest_discover_tests(preylab_parsers_tests DISCOVERY_TIMEOUT 60)

# The simulator never produces what the semantic rules refuse (1000 runs per strategy and
# profile, every format); it needs the simulator, hence its own executable.
add_executable(preylab_rules_property_tests rules_property_test.cpp)
target_link_libraries(preylab_rules_property_tests PRIVATE preylab_sim preylab_parsers
  GTest::gtest_main)
preylab_warnings(preylab_rules_property_tests)
gtest_discover_tests(preylab_rules_property_tests DISCOVERY_TIMEOUT 60)
