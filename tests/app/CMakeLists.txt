# End-to-end tests of the study commands of the `preylab` CLI (ctest label "cli").
add_executable(cli_study_test cli_study_test.cpp)
target_link_libraries(cli_study_test PRIVATE preylab_parsers preylab_core nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_definitions(cli_study_test PRIVATE PREYLAB_CLI="$<TARGET_FILE:preylab>")
add_dependencies(cli_study_test preylab)
preylab_warnings(cli_study_test)
gtest_discover_tests(cli_study_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# The README's example session, run as written from a copy of the repository root's layout.
add_test(NAME readme_examples
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_examples_test.sh ${CMAKE_SOURCE_DIR}
          $<TARGET_FILE:preylab>)
set_tests_properties(readme_examples PROPERTIES LABELS cli TIMEOUT 300)

# The stdin/stdout, --quiet and --json conventions of every command.
add_test(NAME cli_io
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_io_test.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:preylab>)
set_tests_properties(cli_io PROPERTIES LABELS cli TIMEOUT 300)

# `preylab check`: every import rule without writing, exit 0 or 2, --json, --study conflicts.
add_test(NAME cli_check
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_check_test.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:preylab>)
set_tests_properties(cli_check PROPERTIES LABELS cli TIMEOUT 300)

# `preylab plan`: the session, the manifest skeleton and its refusal by import (docs/plan.md).
add_test(NAME cli_plan
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_plan_test.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:preylab>)
set_tests_properties(cli_plan PROPERTIES LABELS cli TIMEOUT 300)
