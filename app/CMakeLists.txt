# app: the `preylab` CLI, the `preylab-gui` desktop app, report and figure rendering.
# The only module where Qt may appear.

# Report and figure rendering (Qt, headless): preylab_report.
add_subdirectory(report)

add_executable(preylab
  cli/main.cpp
  cli/commands.cpp
  cli/options.cpp
  cli/study_commands.cpp
  cli/stats_commands.cpp
  cli/sim_commands.cpp
  cli/analysis_commands.cpp
  cli/calibrate_commands.cpp
)
target_link_libraries(preylab PRIVATE preylab_core preylab_parsers preylab_sim preylab_stats
  preylab_analysis preylab_calibration preylab_report CLI11::CLI11)
preylab_warnings(preylab)
install(TARGETS preylab RUNTIME DESTINATION bin)

# The desktop application.
if(PREYLAB_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
