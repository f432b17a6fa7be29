# stats: statistical tests on plain matrices (Eigen) with Boost.Math distributions.
# Depends on nothing of ours; no Qt.
add_library(preylab_stats
  adjust.cpp
  agreement.cpp
  common.cpp
  exchange.cpp
  effect_size.cpp
  floors.cpp
  friedman.cpp
  permutation.cpp
  posthoc.cpp
  sequential.cpp
  shift_tally.cpp
)
# The repository root, so that includes read "stats/...".
target_include_directories(preylab_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(preylab_stats PUBLIC Eigen3::Eigen Boost::boost PRIVATE Threads::Threads)
preylab_warnings(preylab_stats)
