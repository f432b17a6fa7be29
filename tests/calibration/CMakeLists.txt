# Calibration tests: ABC-SMC on known posteriors, targets, distance, cache; the CLI end to end.
add_executable(preylab_calibration_tests
  abc_smc_test.cpp
  targets_test.cpp
)
target_link_libraries(preylab_calibration_tests PRIVATE preylab_calibration GTest::gtest
  GTest::gtest_main)
target_compile_definitions(preylab_calibration_tests PRIVATE PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
preylab_warnings(preylab_calibration_tests)
gtest_discover_tests(preylab_calibration_tests DISCOVERY_TIMEOUT 60)

if(TARGET preylab)
  add_test(NAME cli_calibrate
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_calibrate_test.sh $<TARGET_FILE:preylab>
      ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_calibrate PROPERTIES LABELS "cli" TIMEOUT 600)
endif()
