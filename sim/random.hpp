#pragma once
// Deterministic random streams for the simulator.
//
// Written here rather than taken from <random>: the standard distributions are not specified
// bit-for-bit, so libstdc++ and libc++ (GCC and clang builds) would give different runs for one
// seed. SplitMix64 (Steele, Lea & Flood 2014) is a counter-based generator: the n-th output is a
// pure function of (key, n), so a stream keyed by (seed, run, robot) gives the same numbers
// whatever thread runs it and in whatever order runs are scheduled.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/hashing.hpp"

namespace preylab::sim {

// SplitMix64's output function, a bijective 64-bit mixer (core/hashing.hpp, its one home).
using core::mix64;

// A key derived from a parent key and one more coordinate (run index, robot id, domain tag).
[[nodiscard]] constexpr std::uint64_t derive_key(std::uint64_t parent, std::uint64_t coordinate) {
  return mix64(parent ^ mix64(coordinate + 0x9e3779b97f4a7c15ULL));
}

class RandomStream {
 public:
  explicit constexpr RandomStream(std::uint64_t key) : key_(key) {}

  [[nodiscard]] constexpr std::uint64_t next_u64() {
    counter_ += 0x9e3779b97f4a7c15ULL;  // golden-ratio increment of SplitMix64
    return mix64(key_ ^ counter_);
  }
  // Uniform in [0, 1) with 53 random bits.
  [[nodiscard]] double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Uniform in [low, high).
  [[nodiscard]] double uniform(double low, double high) { return low + (high - low) * uniform(); }
  // Standard normal by Box–Muller (one of the pair is discarded to keep the stream stateless).
  [[nodiscard]] double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  [[nodiscard]] bool bernoulli(double probability) { return uniform() < probability; }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

// Domain tags keep the streams of different consumers apart.
enum class StreamDomain : std::uint64_t { instance = 1, run = 2, robot = 3, lab = 4 };

[[nodiscard]] constexpr std::uint64_t stream_key(std::uint64_t parent, StreamDomain domain,
                                                 std::uint64_t index) {
  return derive_key(derive_key(parent, static_cast<std::uint64_t>(domain)), index);
}

}  // namespace preylab::sim
