// core/event_blob: the packed event encoding of the study (schema v2) is exact and rejects
// damaged blobs.
#include "core/event_blob.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace preylab {
namespace {
using namespace core;  // NOLINT(google-build-using-namespace)

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(EventBlob, EveryEventComesBackBitForBit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Event> events = {
      {0, 1, EventKind::left_nest, nan},
      {1500, 2, EventKind::prey_gripped, 17.0},          // prey index: an integer
      {1500, 2, EventKind::prey_deposited, 17.0},        // same time: delta 0
      {900, 3, EventKind::gave_up, nan},                 // earlier time: negative delta
      {3'600'000, 4, EventKind::parameter, 0.03812345},  // a fraction: stored as a double
      {3'600'000, -5, EventKind::parameter, -0.0},       // negative zero kept as such
      {std::numeric_limits<std::int64_t>::max(), std::numeric_limits<int>::max(),
       EventKind::back_in_nest, 1e300},
      {std::numeric_limits<std::int64_t>::min(), std::numeric_limits<int>::min(),
       EventKind::parameter, 9007199254740993.0},  // above 2^53: a double
  };
  const std::string blob = pack_events(events);
  const auto back = unpack_events(blob, events.size());
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ((*back)[i].t_ms, events[i].t_ms) << i;
    EXPECT_EQ((*back)[i].robot, events[i].robot) << i;
    EXPECT_EQ((*back)[i].kind, events[i].kind) << i;
    if (std::isnan(events[i].value)) {
      EXPECT_TRUE(std::isnan((*back)[i].value)) << i;
    } else {
      EXPECT_TRUE(same_bits((*back)[i].value, events[i].value)) << i << ": " << (*back)[i].value;
    }
  }
}

TEST(EventBlob, ATypicalEventTakesAFewBytes) {
  // A simulator log's event: a second or so after the previous one, robot 1-4, no value.
  std::vector<Event> events;
  for (int i = 0; i < 1000; ++i) {
    events.push_back(
        Event{i * 1000, 1 + i % 4, EventKind::left_nest, std::numeric_limits<double>::quiet_NaN()});
  }
  EXPECT_LE(pack_events(events).size(), 1000u * 4);  // 1 + 2 + 1 bytes each
  EXPECT_TRUE(pack_events({}).empty());
  EXPECT_TRUE(unpack_events("", 0).has_value());
}

TEST(EventBlob, DamagedBlobsAreRejected) {
  const std::vector<Event> events = {{10, 1, EventKind::prey_gripped, 3.0},
                                     {20, 1, EventKind::parameter, 0.25}};
  const std::string blob = pack_events(events);
  EXPECT_FALSE(unpack_events(blob.substr(0, blob.size() - 1), 2));  // truncated
  EXPECT_FALSE(unpack_events(blob + '\0', 2));                      // trailing bytes
  EXPECT_FALSE(unpack_events(blob, 3));                             // count too large
  EXPECT_FALSE(unpack_events(blob, 1));                             // count too small
  std::string bad_kind = blob;
  bad_kind[0] = static_cast<char>(7);  // kind 7 does not exist
  EXPECT_FALSE(unpack_events(bad_kind, 2));
  EXPECT_FALSE(unpack_events(std::string(1, '\0') + std::string(29, '\xff'), 3));  // endless varint
}

}  // namespace
}  // namespace preylab
