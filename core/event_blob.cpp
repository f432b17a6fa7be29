#include "core/event_blob.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace preylab::core {

namespace {

static_assert(std::endian::native == std::endian::little,
              "the event blob is little endian; add byte swapping for big-endian hosts");

constexpr unsigned kValueNan = 0;
constexpr unsigned kValueInteger = 1;
constexpr unsigned kValueDouble = 2;
// Integers up to 2^53 are exact in a double: beyond that the value is stored as a double.
constexpr double kMaxExactInteger = 9007199254740992.0;

std::uint64_t zigzag(std::int64_t value) {
  return (static_cast<std::uint64_t>(value) << 1) ^ static_cast<std::uint64_t>(value >> 63);
}
std::int64_t unzigzag(std::uint64_t value) {
  return static_cast<std::int64_t>(value >> 1) ^ -static_cast<std::int64_t>(value & 1);
}

void put_varint(std::string& out, std::uint64_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<char>(static_cast<unsigned char>(value | 0x80)));
    value >>= 7;
  }
  out.push_back(static_cast<char>(static_cast<unsigned char>(value)));
}

bool get_varint(const unsigned char*& cursor, const unsigned char* end, std::uint64_t& value) {
  value = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (cursor == end)
      return false;
    const unsigned byte = *cursor++;
    value |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
    if ((byte & 0x80) == 0)
      return true;
  }
  return false;  // more than 10 bytes: not a varint of ours
}

}  // namespace

std::string pack_events(const std::vector<Event>& events) {
  std::string out;
  out.reserve(events.size() * 6);
  std::int64_t previous_t = 0;
  for (const Event& event : events) {
    unsigned tag = kValueDouble;
    if (std::isnan(event.value)) {
      tag = kValueNan;
    } else if (std::trunc(event.value) == event.value &&
               std::fabs(event.value) <= kMaxExactInteger &&
               !(event.value == 0.0 && std::signbit(event.value))) {
      tag = kValueInteger;
    }
    out.push_back(static_cast<char>(static_cast<unsigned>(event.kind) | (tag << 3)));
    // Wrapping difference: exact for any pair of int64 times.
    put_varint(out, zigzag(static_cast<std::int64_t>(static_cast<std::uint64_t>(event.t_ms) -
                                                     static_cast<std::uint64_t>(previous_t))));
    put_varint(out, zigzag(event.robot));
    if (tag == kValueInteger) {
      put_varint(out, zigzag(static_cast<std::int64_t>(event.value)));
    } else if (tag == kValueDouble) {
      char bytes[8];
      std::memcpy(bytes, &event.value, 8);
      out.append(bytes, 8);
    }
    previous_t = event.t_ms;
  }
  return out;
}

std::optional<std::vector<Event>> unpack_events(std::string_view blob, std::size_t count) {
  // Every event takes at least 3 bytes: a count the blob cannot hold is malformed (and never
  // makes us reserve memory for it).
  if (count > blob.size() / 3)
    return std::nullopt;
  std::vector<Event> events;
  events.reserve(count);
  const auto* cursor = reinterpret_cast<const unsigned char*>(blob.data());
  const auto* end = cursor + blob.size();
  std::int64_t previous_t = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (cursor == end)
      return std::nullopt;
    const unsigned head = *cursor++;
    const unsigned kind = head & 7;
    const unsigned tag = head >> 3;
    if (kind > static_cast<unsigned>(EventKind::parameter) || tag > kValueDouble)
      return std::nullopt;
    std::uint64_t delta = 0;
    std::uint64_t robot = 0;
    if (!get_varint(cursor, end, delta) || !get_varint(cursor, end, robot))
      return std::nullopt;
    Event event;
    event.t_ms = static_cast<std::int64_t>(static_cast<std::uint64_t>(previous_t) +
                                           static_cast<std::uint64_t>(unzigzag(delta)));
    const std::int64_t robot_id = unzigzag(robot);
    if (robot_id < std::numeric_limits<int>::min() || robot_id > std::numeric_limits<int>::max())
      return std::nullopt;
    event.robot = static_cast<int>(robot_id);
    event.kind = static_cast<EventKind>(kind);
    if (tag == kValueNan) {
      event.value = std::numeric_limits<double>::quiet_NaN();
    } else if (tag == kValueInteger) {
      std::uint64_t value = 0;
      if (!get_varint(cursor, end, value))
        return std::nullopt;
      event.value = static_cast<double>(unzigzag(value));
    } else {
      if (end - cursor < 8)
        return std::nullopt;
      std::memcpy(&event.value, cursor, 8);
      cursor += 8;
    }
    previous_t = event.t_ms;
    events.push_back(event);
  }
  if (cursor != end)
    return std::nullopt;
  return events;
}

}  // namespace preylab::core
