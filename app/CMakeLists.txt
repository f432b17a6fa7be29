# app: the `preylab` CLI, the `preylab-gui` desktop app, report and figure rendering.
# The only module where Qt may appear.
add_executable(preylab
  cli/main.cpp
  cli/study_commands.cpp
  cli/stats_commands.cpp
  cli/sim_commands.cpp
  cli/analysis_commands.cpp
)
target_link_libraries(preylab PRIVATE preylab_core preylab_parsers preylab_sim preylab_stats CLI11::CLI11)
preylab_warnings(preylab)
install(TARGETS preylab RUNTIME DESTINATION bin)

# Report and figure rendering (Qt, headless) and the desktop application.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()
if(PREYLAB_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
