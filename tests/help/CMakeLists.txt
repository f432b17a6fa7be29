# The CLI's help, man pages and shell completions (ctest label "cli").
add_test(NAME cli_help
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_help_test.sh $<TARGET_FILE:preylab>
          ${PREYLAB_GENERATED})
set_tests_properties(cli_help PROPERTIES LABELS cli TIMEOUT 120)
