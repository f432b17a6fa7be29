# Tests of app/report (figures, HTML) and of the analyze / validate / histogram commands.
# Label "qt": needs Qt (offscreen); "cli": runs the preylab executable.
add_executable(preylab_report_tests figures_test.cpp)
target_link_libraries(preylab_report_tests PRIVATE preylab_report GTest::gtest_main)
preylab_warnings(preylab_report_tests)
gtest_discover_tests(preylab_report_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "qt")

add_executable(preylab_analysis_cli_tests cli_test.cpp golden_test.cpp interfaces_test.cpp)
target_link_libraries(preylab_analysis_cli_tests PRIVATE preylab_report preylab_stats GTest::gtest_main)
target_compile_definitions(preylab_analysis_cli_tests PRIVATE
  PREYLAB_EXE="$<TARGET_FILE:preylab>"
  PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(preylab_analysis_cli_tests preylab)
preylab_warnings(preylab_analysis_cli_tests)
gtest_discover_tests(preylab_analysis_cli_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "cli;qt" TIMEOUT 600)
