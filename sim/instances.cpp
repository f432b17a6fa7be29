#include "sim/instances.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "sim/random.hpp"

namespace preylab::sim {

std::string instance_id(double prey_probability, int index) {
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "-s%04d", index);
  return "p" + format_number(prey_probability) + suffix;
}

std::uint64_t instance_seed(double prey_probability, int index, std::uint64_t campaign_seed) {
  // The probability enters through its shortest text ("0.01"), so 0.01 read from "0.010" and
  // from "1e-2" gives the same family of instances.
  const std::uint64_t text_key = core::fnv1a_64(format_number(prey_probability));
  return stream_key(derive_key(campaign_seed, text_key), StreamDomain::instance,
                    static_cast<std::uint64_t>(index));
}

core::Instance generate_instance(double prey_probability, int index, std::uint64_t campaign_seed,
                                 core::Millis duration_ms, const WorldParams& world) {
  core::Instance instance;
  instance.id = instance_id(prey_probability, index);
  instance.duration_ms = duration_ms;
  instance.prey_probability = prey_probability;
  instance.seed = instance_seed(prey_probability, index, campaign_seed);
  RandomStream rng(*instance.seed);
  // Uniform over the annulus [inner, outer]: radius by inverse CDF of r², angle uniform.
  const double inner = world.nest_radius_cm + world.prey_nest_clearance_cm + world.prey_radius_cm;
  const double outer = world.arena_radius_cm - world.prey_wall_clearance_cm - world.prey_radius_cm;
  const core::Millis seconds = duration_ms / 1000;
  instance.prey.reserve(
      static_cast<std::size_t>(static_cast<double>(seconds) * prey_probability * 1.5) + 8);
  for (core::Millis second = 0; second < seconds; ++second) {
    if (!(rng.uniform() < prey_probability))
      continue;
    const double radius =
        std::sqrt(inner * inner + rng.uniform() * (outer * outer - inner * inner));
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    // Positions rounded to 0.1 cm, as a hand-placed prey is no more precise.
    const double x = std::round(radius * std::cos(angle) * 10.0) / 10.0;
    const double y = std::round(radius * std::sin(angle) * 10.0) / 10.0;
    instance.prey.push_back(core::Prey{second * 1000, x, y});
  }
  return instance;
}

}  // namespace preylab::sim
