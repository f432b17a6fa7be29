# Byte-identical outputs of analyze and validate on sample_logs/ (tests/golden/sample_logs.sha256).
add_test(NAME golden_outputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_outputs_test.sh ${CMAKE_SOURCE_DIR}
          $<TARGET_FILE:preylab>)
set_tests_properties(golden_outputs PROPERTIES LABELS "cli;qt" TIMEOUT 300)
