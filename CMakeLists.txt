cmake_minimum_required(VERSION 3.25)
project(preylab VERSION 0.1.0 LANGUAGES CXX)

# Module dependency rule (checked by tests/qt_free_modules_test):
#   stats    -> (nothing of ours)          } the two ground floors,
#   core     -> (nothing of ours)          } independent of each other
#   parsers  -> core
#   sim      -> core, parsers
#   analysis -> core, stats (the thesis' analysis and sim-vs-real validation)
#   calibration -> sim, stats (ABC-SMC fitting of the simulator's assumed parameters)
#   usecases -> core, parsers, stats, sim, analysis, calibration (what a user does; no Qt)
#   app      -> everything; the only place Qt may appear.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PREYLAB_WERROR "Treat warnings as errors" OFF)
option(PREYLAB_BUILD_APP "Build app/: the preylab CLI and report rendering (needs Qt)" ON)
option(PREYLAB_BUILD_GUI "Build the preylab-gui desktop application (needs PREYLAB_BUILD_APP)" ON)
option(PREYLAB_BUILD_TESTS "Build the tests" ON)
option(PREYLAB_BUILD_BENCH "Build the benchmarks" ON)
option(PREYLAB_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(PREYLAB_SANITIZE "Build with ASan+UBSan" OFF)

include(cmake/warnings.cmake)
include(cmake/version.cmake)

find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(tomlplusplus REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(Threads REQUIRED)

if(PREYLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

add_subdirectory(stats)
add_subdirectory(core)
add_subdirectory(parsers)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(calibration)
add_subdirectory(usecases)
if(PREYLAB_BUILD_APP)
  add_subdirectory(app)
endif()

if(PREYLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PREYLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Installation and the Debian package (cmake/packaging.cmake).
include(cmake/packaging.cmake OPTIONAL)
