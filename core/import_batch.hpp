#pragma once
// Everything one import brings, fully parsed and checked, before anything is written.
// Produced by parsers::load_inputs(), consumed by StudyStore::import_batch() in one transaction.
#include <string>
#include <vector>

#include "core/model.hpp"

namespace preylab::core {

struct RawFile {
  std::string path;    // as given by the user
  std::string format;  // see SourceFile::format
  std::string sha256;  // hex of bytes
  std::string bytes;   // the exact bytes read (kept in the store so nothing is lost)
};

struct ImportBatch {
  std::vector<RawFile> files;
  std::vector<Instance> instances;
  std::vector<Run> runs;  // each run's provenance names the files it came from
  std::vector<Diagnostic> diagnostics;  // errors and warnings of every file, with positions
};

}  // namespace preylab::core
