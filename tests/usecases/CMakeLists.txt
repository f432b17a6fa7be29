# Qt-free tests of the use cases (usecases/): run selection, histogram, validate's options,
# export's tables, analyze's source restriction.
add_executable(preylab_usecases_tests
  run_selection_test.cpp
  histogram_test.cpp
  validate_test.cpp
  export_test.cpp
  analyze_test.cpp
)
target_link_libraries(preylab_usecases_tests PRIVATE preylab_usecases GTest::gtest_main)
target_include_directories(preylab_usecases_tests PRIVATE ${CMAKE_SOURCE_DIR})
preylab_warnings(preylab_usecases_tests)
gtest_discover_tests(preylab_usecases_tests DISCOVERY_TIMEOUT 60)

# import and check (usecases/check_inputs, usecases/import_inputs), on the parsers' fixture
# session copied to a temporary folder.
add_executable(preylab_usecases_import_tests check_inputs_test.cpp)
target_link_libraries(preylab_usecases_import_tests PRIVATE preylab_usecases GTest::gtest_main)
target_compile_definitions(preylab_usecases_import_tests PRIVATE
  PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
preylab_warnings(preylab_usecases_import_tests)
gtest_discover_tests(preylab_usecases_import_tests DISCOVERY_TIMEOUT 60)
