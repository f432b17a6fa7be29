#pragma once
// The one home of the tool's non-cryptographic hashes and seed derivations (sha256.hpp holds
// the cryptographic one). Every value here is part of the tool's outputs (instance and run
// seeds, the seeds of the analysis' resamplings, calibration's batch names): changing one
// changes results, so each function is fixed as written and tested against known values
// (tests/core/hashing_test.cpp).
//
// stats/ keeps its own SplitMix64 step (stats/rng.hpp) because stats depends on nothing of ours;
// both are the published SplitMix64 (Steele, Lea & Flood 2014) and agree bit for bit (tested).
#include <cstdint>
#include <string>
#include <string_view>

namespace preylab::core {

// FNV-1a, 64 bit (offset basis 0xcbf29ce484222325, prime 0x100000001b3), over the bytes of
// `text`: keys seeds by a label or a setup's text.
[[nodiscard]] constexpr std::uint64_t fnv1a_64(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}
// fnv1a_64 as 16 lower-case hex digits (calibration's batch and cache names).
[[nodiscard]] std::string fnv1a_64_hex(std::string_view text);

// SplitMix64's output function: a bijective 64-bit mixer.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
// SplitMix64 step: advances `state` by the golden-ratio increment and returns mix64 of it.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9e3779b97f4a7c15ULL;
  return mix64(state);
}

// The two seed derivations of the analysis. Both give a task (a test, a check, a resampling) a
// seed of its own from the user's --seed and a label naming the task, so results depend on
// neither the order nor the thread in which tasks run. They differ, and both are kept as they
// are because each fixes published results:
//
// derive_seed: the label's hash mixed once on its own, xor-ed into the seed, mixed again —
//   splitmix64(seed ^ splitmix64(fnv1a_64(label))). Every test, resampling, forecast and plan
//   shuffle of analyze, validate and plan.
[[nodiscard]] constexpr std::uint64_t derive_seed(std::uint64_t seed, std::string_view label) {
  std::uint64_t state = fnv1a_64(label);
  std::uint64_t mixed = seed ^ splitmix64(state);
  return splitmix64(mixed);
}
// derive_check_seed: the label's hash xor-ed into the seed and mixed once —
//   splitmix64(seed ^ fnv1a_64(label)). The bootstrap intervals of the sim-vs-real checks
//   (analysis/sim_real_checks.cpp).
[[nodiscard]] constexpr std::uint64_t derive_check_seed(std::uint64_t seed,
                                                        std::string_view label) {
  std::uint64_t state = seed ^ fnv1a_64(label);
  return splitmix64(state);
}

}  // namespace preylab::core
