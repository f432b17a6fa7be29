# core: common experiment model, metrics, study store, validation. No Qt. Depends on stats.
find_package(OpenSSL REQUIRED)
add_library(preylab_core
  diagnostic.cpp
  model.cpp
  metrics.cpp
  sha256.cpp
  study_store.cpp
  store_schema.cpp
)
target_include_directories(preylab_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(preylab_core PUBLIC preylab_stats PRIVATE SQLite::SQLite3 OpenSSL::Crypto
  nlohmann_json::nlohmann_json)
preylab_warnings(preylab_core)

# Sim-vs-real validation (core/validation/): its own target, built on preylab_core and stats.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
