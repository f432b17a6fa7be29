# Tests of preylab-gui: Qt-free view logic (robot timelines, study matrix) and end-to-end widget
# tests under the offscreen platform (label "qt"). Screenshots: <build>/tests/gui/screenshots.
add_executable(gui_logic_test robot_timeline_test.cpp)
target_link_libraries(gui_logic_test PRIVATE preylab_gui_timeline preylab_report GTest::gtest_main)
preylab_warnings(gui_logic_test)
gtest_discover_tests(gui_logic_test DISCOVERY_TIMEOUT 60)

if(TARGET preylab_gui_lib)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
  add_executable(gui_wizard_test gui_test_main.cpp wizard_test.cpp)
  target_link_libraries(gui_wizard_test PRIVATE preylab_gui_lib preylab_parsers Qt6::Test GTest::gtest)
  target_compile_definitions(gui_wizard_test PRIVATE
    PREYLAB_GUI_ARTIFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}/screenshots"
    PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  preylab_warnings(gui_wizard_test)
  gtest_discover_tests(gui_wizard_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS qt ENVIRONMENT QT_QPA_PLATFORM=offscreen)

  add_executable(gui_views_test gui_test_main.cpp views_test.cpp)
  target_link_libraries(gui_views_test PRIVATE preylab_gui_lib preylab_parsers Qt6::Test GTest::gtest)
  target_compile_definitions(gui_views_test PRIVATE
    PREYLAB_GUI_ARTIFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}/screenshots"
    PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PREYLAB_CLI="$<TARGET_FILE:preylab>")
  add_dependencies(gui_views_test preylab)
  preylab_warnings(gui_views_test)
  gtest_discover_tests(gui_views_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS qt ENVIRONMENT QT_QPA_PLATFORM=offscreen TIMEOUT 300)

  # --help and --version need no display: run with no DISPLAY and the xcb platform forced.
  foreach(flag help version)
    add_test(NAME gui_${flag}_without_display
      COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY QT_QPA_PLATFORM=xcb
        $<TARGET_FILE:preylab-gui> --${flag})
  endforeach()
  set_tests_properties(gui_help_without_display PROPERTIES LABELS qt
    PASS_REGULAR_EXPRESSION "Usage: .*preylab-gui \\[options\\] \\[study\\]")
  set_tests_properties(gui_version_without_display PROPERTIES LABELS qt
    PASS_REGULAR_EXPRESSION "^preylab-gui [0-9]+\\.[0-9]+")

  add_executable(gui_end_to_end_test gui_test_main.cpp end_to_end_test.cpp)
  target_link_libraries(gui_end_to_end_test PRIVATE preylab_gui_lib Qt6::Test GTest::gtest)
  target_compile_definitions(gui_end_to_end_test PRIVATE
    PREYLAB_GUI_ARTIFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}/screenshots"
    PREYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  preylab_warnings(gui_end_to_end_test)
  gtest_discover_tests(gui_end_to_end_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS qt ENVIRONMENT QT_QPA_PLATFORM=offscreen TIMEOUT 900)
endif()

# The Debian package, extracted into a scratch root, runs (needs both binaries built).
if(TARGET preylab-gui AND TARGET preylab)
  add_test(NAME package_install
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_install -DCPACK=${CMAKE_CPACK_COMMAND}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/package_install_test.cmake)
  set_tests_properties(package_install PROPERTIES LABELS "cli;qt" TIMEOUT 900)
endif()
