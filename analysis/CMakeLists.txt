# analysis: the analysis pipeline and sim-vs-real validation. No Qt.
add_library(preylab_analysis
  analysis.cpp
  anytime_validation.cpp
  histogram.cpp
  validation.cpp
  sim_real_checks.cpp
  fixed_design.cpp
  verdict.cpp
  results.cpp
  session_plan.cpp
)
target_link_libraries(preylab_analysis PUBLIC preylab_core preylab_stats nlohmann_json::nlohmann_json)
preylab_warnings(preylab_analysis)
