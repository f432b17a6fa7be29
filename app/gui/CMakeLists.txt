# preylab-gui: the desktop application (Qt 6 Widgets). All windows live in the static library
# preylab_gui_lib so tests/gui drives the same code the executable runs.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Concurrent)

add_library(preylab_gui_timeline STATIC study_matrix.cpp)
target_link_libraries(preylab_gui_timeline PUBLIC preylab_core)
preylab_warnings(preylab_gui_timeline)

add_library(preylab_gui_lib STATIC
  main_window.cpp main_window.hpp
  study_browser.cpp study_browser.hpp
  run_timeline_widget.cpp run_timeline_widget.hpp
  import_wizard.cpp import_wizard.hpp
  results_view.cpp results_view.hpp
  figure_view.cpp figure_view.hpp
  figure_export.cpp figure_export.hpp
  result_table.cpp result_table.hpp
  preferences.cpp preferences.hpp
  source_viewer.cpp source_viewer.hpp
  widget_helpers.hpp
)
set_target_properties(preylab_gui_lib PROPERTIES AUTOMOC ON)
target_link_libraries(preylab_gui_lib PUBLIC preylab_gui_timeline preylab_core preylab_parsers
  preylab_analysis preylab_usecases preylab_report Qt6::Widgets Qt6::Concurrent)
preylab_warnings(preylab_gui_lib)
# Help › documents: from the source tree when not installed (share/doc/preylab).
target_compile_definitions(preylab_gui_lib PRIVATE PREYLAB_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs")

add_executable(preylab-gui main.cpp)
target_link_libraries(preylab-gui PRIVATE preylab_gui_lib)
preylab_warnings(preylab-gui)
install(TARGETS preylab-gui RUNTIME DESTINATION bin)
