#pragma once
// Instance generator (docs/method.md §2): each second a prey appears with probability p at a
// uniformly random position of the arena outside the nest, kept clear of the wall.
#include <cstdint>
#include <string>

#include "core/model.hpp"
#include "sim/params.hpp"

namespace preylab::sim {

// Instance `index` of the family (campaign_seed, prey_probability); its seed is derived from
// both, so `instances generate --seed S` and `simulate --seed S` share instances: instance k is
// the prey list of replicate k of every setup with that probability. content_hash is left empty
// (filled by the writer side, parsers::instance_content_hash).
[[nodiscard]] core::Instance generate_instance(double prey_probability, int index,
                                               std::uint64_t campaign_seed,
                                               core::Millis duration_ms, const WorldParams& world);

// "p0.01-s0007"
[[nodiscard]] std::string instance_id(double prey_probability, int index);

// The seed of instance `index` (recorded in Instance::seed).
[[nodiscard]] std::uint64_t instance_seed(double prey_probability, int index,
                                          std::uint64_t campaign_seed);

}  // namespace preylab::sim
