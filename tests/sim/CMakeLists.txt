# Simulator tests: strategy traces, world scenarios, instances, parameters, campaign determinism.
add_executable(preylab_sim_tests
  strategy_test.cpp
  world_test.cpp
  params_test.cpp
  campaign_test.cpp
  files_test.cpp
  lab_seed_test.cpp
)
target_link_libraries(preylab_sim_tests PRIVATE preylab_sim GTest::gtest GTest::gtest_main)
target_compile_definitions(preylab_sim_tests PRIVATE PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
preylab_warnings(preylab_sim_tests)
gtest_discover_tests(preylab_sim_tests DISCOVERY_TIMEOUT 60)

# The simulator commands end to end through the CLI.
if(TARGET preylab)
  add_test(NAME cli_sim_commands
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sim_test.sh $<TARGET_FILE:preylab>)
  set_tests_properties(cli_sim_commands PROPERTIES LABELS "cli" TIMEOUT 300)
endif()

# --executor slurm on a real single-node Slurm (scripts/local-slurm.sh, needs root); skipped
# with the reason where Slurm cannot start.
if(TARGET preylab)
  add_test(NAME cli_slurm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:preylab> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_slurm PROPERTIES LABELS "cli;slurm" TIMEOUT 900 SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE)
endif()
if(TARGET preylab)
  add_test(NAME cli_lab_seed
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_lab_seed_test.sh $<TARGET_FILE:preylab>)
  set_tests_properties(cli_lab_seed PROPERTIES LABELS "cli" TIMEOUT 300)
endif()
