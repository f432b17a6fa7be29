# Qt-free tests of analysis (analysis pipeline, validation items, histograms, results.json).
add_executable(preylab_analysis_tests
  analysis_test.cpp
  anytime_validation_test.cpp
  validation_test.cpp
  results_test.cpp
  sim_real_checks_test.cpp
  session_plan_test.cpp
)
target_link_libraries(preylab_analysis_tests PRIVATE preylab_analysis GTest::gtest_main)
preylab_warnings(preylab_analysis_tests)
gtest_discover_tests(preylab_analysis_tests DISCOVERY_TIMEOUT 60)
