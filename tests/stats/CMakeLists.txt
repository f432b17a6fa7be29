# Unit tests of stats/: every reference value cites its source (tests/reference-values.md B-D).
add_executable(preylab_stats_tests
  adjust_test.cpp
  agreement_test.cpp
  effect_size_test.cpp
  exchange_test.cpp
  fast_path_test.cpp
  floors_test.cpp
  friedman_test.cpp
  permutation_test.cpp
  posthoc_test.cpp
  sequential_test.cpp
  shift_tally_test.cpp
)
target_link_libraries(preylab_stats_tests PRIVATE preylab_stats GTest::gtest_main)
preylab_warnings(preylab_stats_tests)
gtest_discover_tests(preylab_stats_tests DISCOVERY_TIMEOUT 60)

# The `preylab stats` commands end to end (needs the CLI).
if(TARGET preylab)
  add_test(NAME stats_cli COMMAND ${CMAKE_COMMAND} -DPREYLAB=$<TARGET_FILE:preylab>
    -DDATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
  set_tests_properties(stats_cli PROPERTIES LABELS "cli")
endif()
