#pragma once
// Turns the files a user names (folders are walked) into one checked ImportBatch: detects each
// file's format by content, parses it, assembles lab-session runs from a manifest and its RCX
// downloads, and cross-checks instance ids/hashes and robot counts. Nothing is written here; the
// CLI and the GUI both call this, show the diagnostics, then hand the batch to the store.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/import_batch.hpp"
#include "parsers/formats.hpp"

namespace preylab::parsers {

inline constexpr const char* kStdinPath = "-";
inline constexpr const char* kStdinName = "<stdin>";

// A manifest held in memory (the GUI's session form written with write_manifest): read as a
// file named `name`, which is also the folder its relative paths are resolved against.
struct MemoryFile {
  std::string name;
  std::string bytes;
};

struct LoadOptions {
  std::vector<std::string> manifests;  // --manifest files (a manifest found among paths counts too)
  std::vector<std::string> paths;      // files or folders
  // "-" among `manifests` or `paths` is stdin: the caller reads it (parsers never touch the
  // process's stdin) and hands its bytes here; they are detected, parsed and kept as raw input
  // under `stdin_name`, which also positions every diagnostic ("<stdin>:12:3: ...") and is the
  // folder a manifest's relative paths are resolved against (default: the current folder).
  std::optional<std::string> stdin_bytes;
  std::string stdin_name = kStdinName;
  std::vector<MemoryFile> memory_manifests;  // read as manifests, after `manifests`
  Progress progress;                         // bytes over all files
  // Files above this size are parsed as they are read, never held in memory whole; the store
  // copies them from disk and checks their SHA-256 (core::RawFile::stream_from).
  std::uint64_t stream_above_bytes = std::uint64_t{8} << 20;  // 8 MiB
  // Looks up an instance already in the study, for runs whose instance is not among the
  // inputs (the semantic checks need it); empty = no study to look in.
  std::function<std::optional<core::Instance>(const std::string& instance_id)> stored_instance;
};

// Every run is checked against its instance and itself (core::check_run); batch.diagnostics
// holds the errors, warnings and notes of every file and run. Whether the batch may be written
// is decided by core::accept_import() (errors reject; warnings reject unless lenient).
// A folder holding a file of this name is skipped when a folder is walked (not when named
// directly): the work folder of a Slurm job array (OUT/slurm/) carries it.
inline constexpr const char* kNotInputMarker = ".preylab-not-input";

[[nodiscard]] core::ImportBatch load_inputs(const LoadOptions& options);

// Builds the Run of one manifest entry from its instance and RCX downloads (robot count and ids
// against the manifest, events sorted, provenance left for the caller to fill).
[[nodiscard]] core::Expected<core::Run> assemble_lab_run(const LabSession& session,
                                                         const LabRun& run,
                                                         const core::Instance& instance,
                                                         const std::vector<RcxDownload>& downloads,
                                                         const std::string& manifest_file);

}  // namespace preylab::parsers
