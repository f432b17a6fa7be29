# analysis: the analysis pipeline and sim-vs-real validation. No Qt.
add_library(preylab_analysis
  analysis.cpp
  histogram.cpp
  validation.cpp
  sim_real_checks.cpp
  verdict.cpp
  results.cpp
)
target_link_libraries(preylab_analysis PUBLIC preylab_core preylab_stats nlohmann_json::nlohmann_json)
preylab_warnings(preylab_analysis)
