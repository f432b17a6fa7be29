# sim: simulator, strategies, instance generator, campaign runner. No Qt. Depends on core, parsers.
add_library(preylab_sim STATIC
  params.cpp
  strategies.cpp
  instances.cpp
  world.cpp
  campaign.cpp
  job_array.cpp
)
target_link_libraries(preylab_sim PUBLIC preylab_core preylab_parsers PkgConfig::tomlplusplus
  Threads::Threads)
preylab_warnings(preylab_sim)
