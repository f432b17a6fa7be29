# sim: simulator, strategies, instance generator, campaign runner. No Qt. Depends on core, parsers.
add_library(preylab_sim INTERFACE)
target_link_libraries(preylab_sim INTERFACE preylab_core preylab_parsers)
