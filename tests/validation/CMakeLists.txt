# Qt-free tests of core/validation (analysis pipeline, validation items, histograms, results.json).
add_executable(preylab_validation_tests
  kernels_test.cpp
  analysis_test.cpp
  validation_test.cpp
  results_test.cpp
)
target_link_libraries(preylab_validation_tests PRIVATE preylab_validation GTest::gtest_main)
preylab_warnings(preylab_validation_tests)
gtest_discover_tests(preylab_validation_tests DISCOVERY_TIMEOUT 60)
