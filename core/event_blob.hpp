#pragma once
// The events of one run packed into one blob: how the study stores them (schema v2,
// docs/study-store.md "Event blob"). One row per event made a 15-million-event log take most of
// an import in SQLite's B-tree; a packed blob is written and read in one piece and takes about
// 5 bytes per event instead of ~30.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.hpp"

namespace preylab::core {

// Name of the encoding written by pack_events(), stored next to each blob.
inline constexpr std::string_view kEventBlobEncoding = "packed-v1";

// Per event, in order: a byte (bits 0-2 kind, bits 3-4 how the value follows: 0 = NaN,
// 1 = an integer as a zigzag varint, 2 = an IEEE double, 8 bytes little endian), the zigzag
// varint of t_ms minus the previous event's t_ms (0 before the first), the zigzag varint of the
// robot id, then the value. Exact: every Event comes back bit for bit (NaN as a quiet NaN).
[[nodiscard]] std::string pack_events(const std::vector<Event>& events);

// The `count` events of a blob from pack_events(); nullopt when the blob is malformed
// (truncated, an unknown kind or tag, trailing bytes).
[[nodiscard]] std::optional<std::vector<Event>> unpack_events(std::string_view blob,
                                                              std::size_t count);

}  // namespace preylab::core
