#pragma once
// The one random generator of stats/: xoshiro256** (Blackman & Vigna 2018) seeded through
// SplitMix64. Written here rather than std::mt19937_64 + std:: distributions because the
// distributions differ across standard libraries; with this generator and the bit/uniform
// derivations below, seeded results are identical on every platform and build type.
#include <array>
#include <cstdint>

namespace preylab::stats {

// SplitMix64 step: advances `state` and returns a well-mixed 64-bit value.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Xoshiro256 {
 public:
  // Stream `stream` of seed `seed`: independent chunks of one Monte Carlo run use
  // stream = chunk index, so results do not depend on how chunks are spread over threads.
  explicit constexpr Xoshiro256(std::uint64_t seed, std::uint64_t stream = 0) {
    std::uint64_t mix = seed ^ (stream * 0xD1B54A32D192ED03ULL);
    std::uint64_t sm = splitmix64(mix);
    for (auto& word : state_)
      word = splitmix64(sm);
  }

  [[nodiscard]] constexpr std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform double in [0, 1) from the top 53 bits.
  [[nodiscard]] constexpr double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // Uniform integer in [0, n), n >= 1, by Lemire's multiply-shift with rejection (unbiased).
  [[nodiscard]] std::uint64_t below(std::uint64_t n);

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> state_{};
};

}  // namespace preylab::stats
