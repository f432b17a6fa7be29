# parsers: RCX downloads, simulator logs, instances, lab-session manifests -> core model. No Qt.
add_library(preylab_parsers INTERFACE)
target_link_libraries(preylab_parsers INTERFACE preylab_core)
