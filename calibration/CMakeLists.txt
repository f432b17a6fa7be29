# calibration: ABC-SMC fitting of the simulator's assumed parameters to target tables.
# No Qt. Depends on sim (the model) and stats (the published-conclusion tests of the distance).
add_library(preylab_calibration STATIC
  abc_smc.cpp
  targets.cpp
  run.cpp
)
target_link_libraries(preylab_calibration PUBLIC preylab_sim preylab_stats Eigen3::Eigen
  PkgConfig::tomlplusplus Threads::Threads)
preylab_warnings(preylab_calibration)
