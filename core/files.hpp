#pragma once
// The one home of whole-file reads and crash-safe writes: every output the tool writes (reports,
// figures, tables, simulator logs, calibration files, plans) goes through write_file_atomically
// or replace_file_atomically. A write that the file system refuses (disk full, no permission)
// is a failure of the machine, not of the user's input: it throws std::runtime_error, which the
// app reports as exit 3 (core/diagnostic.hpp, "The error rule").
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace preylab::core {

// Writes through a temporary `path.partial-PID-N` of this writer's own and a rename, so an
// interrupted run never leaves a half-written output that a resume would mistake for a valid
// one, and concurrent writers of the same file (Slurm array tasks, threads) never disturb each
// other: the last rename wins, a reader sees one whole version. Creates parent folders; a failed
// write removes its temporary. Throws std::runtime_error when the file cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// The same write into a folder that must exist already (a user's `--out FILE`: a missing folder
// is an error, not made on the fly).
void replace_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// The same crash-safe replacement for writers that can only write to a path of their own
// (Qt's SVG and PDF writers, libpng): `write` writes the whole file to the temporary path it is
// given and returns whether it succeeded; the temporary then replaces `path` by a rename. `path`'s
// folder must exist. Returns false, leaving nothing behind, when `write` or the rename fails.
[[nodiscard]] bool write_through_temporary(
    const std::filesystem::path& path,
    const std::function<bool(const std::filesystem::path& temporary)>& write);

// Removes, below `folder`, the temporaries write_file_atomically leaves when its process is
// killed mid-write (names ending in ".partial-PID-N"); returns how many. Only for a moment when
// nothing else writes there (a whole-campaign run, the collect pass after a job array), since a
// live writer's temporary looks the same. A missing folder is not an error.
std::size_t remove_leftover_temporaries(const std::filesystem::path& folder);

// The whole file, or nullopt when it cannot be opened.
[[nodiscard]] std::optional<std::string> read_file(const std::filesystem::path& path);

}  // namespace preylab::core
