# Unit tests of core/: model, metrics (hand-computed), sha256.
add_executable(core_test model_test.cpp metrics_test.cpp run_checks_test.cpp sha256_test.cpp
  event_blob_test.cpp table_test.cpp text_test.cpp hashing_test.cpp number_table_test.cpp)
target_link_libraries(core_test PRIVATE preylab_core GTest::gtest_main)
preylab_warnings(core_test)
gtest_discover_tests(core_test DISCOVERY_TIMEOUT 60)
