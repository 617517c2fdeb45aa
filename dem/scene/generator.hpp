// The grain generator of a scene: its "generator" section (dem/scene/scene.hpp) and the
// non-overlapping grains it makes, on a lattice or by random sequential insertion.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/core/engine.hpp"

namespace entrain::dem {

struct GeneratorSpec {
  enum class Kind { random, lattice } kind = Kind::random;
  std::int64_t count = 0;
  double diameter_min_m = 0.0, diameter_max_m = 0.0;  ///< uniform in [min, max]
  Vec3 region_lo_m, region_hi_m;
  std::uint64_t seed = 1;
  double spacing_m = 0.0;  ///< lattice spacing (0: 1.1 * max diameter)
  double jitter_m = 0.0;   ///< lattice: uniform random offset per axis in [-jitter, jitter]
  Vec3 velocity_m_s;
};

GeneratorSpec parse_generator(const nlohmann::json& j, const std::string& pointer);

/// Non-overlapping grains (random: sequential insertion with overlap rejection; throws
/// ConfigError if the region cannot hold count grains after many tries). The same spec gives
/// the same grains, bit for bit (std::mt19937_64 seeded with spec.seed).
std::vector<GrainInit> generate_grains(const GeneratorSpec& g);

}  // namespace entrain::dem
