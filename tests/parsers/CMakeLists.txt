# Parser tests: round trips of all five formats, every corruption kind, format detection and
# load_inputs over small fixtures (tests/parsers/fixtures/, inline strings and temp folders).
add_executable(preylab_parsers_tests
  corruption_test.cpp
  detect_format_test.cpp
  fuzz_regression_test.cpp
  load_inputs_test.cpp
  round_trip_test.cpp
)
target_link_libraries(preylab_parsers_tests PRIVATE preylab_parsers GTest::gtest_main)
target_compile_definitions(preylab_parsers_tests PRIVATE
  PREYLAB_PARSERS_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
preylab_warnings(preylab_parsers_tests)
gtest_discover_tests(preylab_parsers_tests DISCOVERY_TIMEOUT 60)
