# core: common experiment model, metrics, study store. No Qt. Depends on nothing of ours.
find_package(OpenSSL REQUIRED)
add_library(preylab_core
  csv.cpp
  diagnostic.cpp
  files.cpp
  hashing.cpp
  event_blob.cpp
  run_checks.cpp
  model.cpp
  metrics.cpp
  sha256.cpp
  strategy_kinds.cpp
  table.cpp
  text.cpp
  study_store.cpp
  store_schema.cpp
)
target_include_directories(preylab_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(preylab_core PRIVATE SQLite::SQLite3 OpenSSL::Crypto)
# Public: core/table.hpp hands out JSON rows.
target_link_libraries(preylab_core PUBLIC nlohmann_json::nlohmann_json)
preylab_warnings(preylab_core)

