# stats: statistical tests on plain matrices. Depends on nothing of ours; no Qt.
add_library(preylab_stats INTERFACE)
target_include_directories(preylab_stats INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(preylab_stats INTERFACE Eigen3::Eigen Boost::boost)
