#pragma once
// Everything one import brings, fully parsed and checked, before anything is written.
// Produced by parsers::load_inputs(), consumed by StudyStore::import_batch() in one transaction.
#include <cstdint>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace preylab::core {

struct RawFile {
  std::string path;    // as given by the user
  std::string format;  // see SourceFile::format
  std::string sha256;  // hex of bytes
  std::string bytes;   // the exact bytes read (kept in the store so nothing is lost)
  // A file too large to hold in memory (parsed as it was read): `bytes` stays empty, and the
  // store copies the file from this path in pieces, refusing the import unless the copy still
  // has `size_bytes` bytes hashing to `sha256`.
  std::string stream_from;
  std::int64_t size_bytes = 0;  // of a streamed file
  [[nodiscard]] std::int64_t size() const {
    return stream_from.empty() ? static_cast<std::int64_t>(bytes.size()) : size_bytes;
  }
};

struct ImportBatch {
  std::vector<RawFile> files;
  std::vector<Instance> instances;
  std::vector<Run> runs;                // each run's provenance names the files it came from
  std::vector<Diagnostic> diagnostics;  // errors and warnings of every file, with positions
};

}  // namespace preylab::core
