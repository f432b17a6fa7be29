# Study store tests: import, dedupe, conflicts, versions, schema checks, crash safety.
add_executable(store_test store_test.cpp)
target_link_libraries(store_test PRIVATE preylab_core SQLite::SQLite3 GTest::gtest_main)
preylab_warnings(store_test)
gtest_discover_tests(store_test DISCOVERY_TIMEOUT 60)

# Imports in a child process that the crash test SIGKILLs mid-transaction.
add_executable(store_crash_helper store_crash_helper.cpp)
target_link_libraries(store_crash_helper PRIVATE preylab_core)
preylab_warnings(store_crash_helper)

add_executable(store_crash_test store_crash_test.cpp)
target_link_libraries(store_crash_test PRIVATE preylab_core GTest::gtest_main)
target_compile_definitions(store_crash_test PRIVATE
  PREYLAB_STORE_CRASH_HELPER="$<TARGET_FILE:store_crash_helper>")
add_dependencies(store_crash_test store_crash_helper)
preylab_warnings(store_crash_test)
gtest_discover_tests(store_crash_test DISCOVERY_TIMEOUT 60)

# Two processes creating one study at once (fork; the interleaving is forced by the progress
# callback): no committed data is ever removed.
add_executable(store_concurrency_test store_concurrency_test.cpp)
target_link_libraries(store_concurrency_test PRIVATE preylab_core GTest::gtest_main)
preylab_warnings(store_concurrency_test)
gtest_discover_tests(store_concurrency_test DISCOVERY_TIMEOUT 60)

# A study written by schema version 1 opens under the current schema with every event intact.
add_executable(store_migration_test store_migration_test.cpp)
target_link_libraries(store_migration_test PRIVATE preylab_core preylab_parsers SQLite::SQLite3
  GTest::gtest_main)
target_compile_definitions(store_migration_test PRIVATE
  PREYLAB_STORE_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
preylab_warnings(store_migration_test)
gtest_discover_tests(store_migration_test DISCOVERY_TIMEOUT 60)

# The validation ledger (schema 3): round trip, the look-number race, fixed margins, studies of
# schemas 1 and 2 migrating to an empty ledger, and a validate SIGKILLed while recording a look.
add_executable(validation_ledger_test validation_ledger_test.cpp)
target_link_libraries(validation_ledger_test PRIVATE preylab_core SQLite::SQLite3
  GTest::gtest_main)
target_compile_definitions(validation_ledger_test PRIVATE
  PREYLAB_STORE_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
preylab_warnings(validation_ledger_test)
gtest_discover_tests(validation_ledger_test DISCOVERY_TIMEOUT 60)
