#include "dem/scene/generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "common/field_ranges.hpp"
#include "common/json_fields.hpp"
#include "dem/core/error.hpp"
#include "dem/scene/json_fields.hpp"

namespace entrain::dem {

using nlohmann::json;

namespace {

/// Lattice spacing and jitter.
constexpr common::Range kGeneratorLength_m = common::Range::closed(0.0, 1.0);
constexpr std::int64_t kMaxGeneratedGrains = 100000000;

/// The diameters: diameter_m, or diameter_range_m [min, max] with min <= max.
void parse_diameters(const json& j, const std::string& pointer, GeneratorSpec& g) {
  if (j.contains("diameter_m") == j.contains("diameter_range_m"))
    throw ConfigError(pointer + ": give exactly one of diameter_m, diameter_range_m");
  if (j.contains("diameter_m")) {
    g.diameter_min_m = g.diameter_max_m =
        get_number(j, pointer, "diameter_m", 0.0, common::ranges::kDiameter_m, "m");
    return;
  }
  const std::string where = common::child_pointer(pointer, "diameter_range_m");
  const json& r = j["diameter_range_m"];
  if (!r.is_array() || r.size() != 2)
    throw ConfigError(where + ": expected [min, max] in m, found " + common::json_type_name(r));
  with_config_errors([&] {
    g.diameter_min_m = common::number_value(r[0], where + "/0", common::ranges::kDiameter_m, "m");
    g.diameter_max_m = common::number_value(r[1], where + "/1", common::ranges::kDiameter_m, "m");
  });
  if (!(g.diameter_max_m >= g.diameter_min_m))
    throw ConfigError(where + ": need min <= max, got [" + common::format_number(g.diameter_min_m) +
                      ", " + common::format_number(g.diameter_max_m) + "]");
}

/// region_lo_m and region_hi_m (both required), hi above lo on every axis.
void parse_region(const json& j, const std::string& pointer, GeneratorSpec& g) {
  if (!j.contains("region_lo_m") || !j.contains("region_hi_m"))
    throw ConfigError(pointer + ": region_lo_m and region_hi_m are required");
  g.region_lo_m = get_vec3(j, pointer, "region_lo_m", {});
  g.region_hi_m = get_vec3(j, pointer, "region_hi_m", {});
  if (!(g.region_hi_m.x > g.region_lo_m.x && g.region_hi_m.y > g.region_lo_m.y &&
        g.region_hi_m.z > g.region_lo_m.z))
    throw ConfigError(common::child_pointer(pointer, "region_hi_m") +
                      ": each component must exceed region_lo_m's");
}

/// The generator's random numbers: one stream for diameters, jitter and positions, drawn in
/// the order the grains are made.
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : rng_(seed) {}
  double uniform() { return u01_(rng_); }
  /// Uniform in [min, max] (no draw for a single size).
  double diameter(const GeneratorSpec& g) {
    return g.diameter_max_m > g.diameter_min_m
               ? g.diameter_min_m + (g.diameter_max_m - g.diameter_min_m) * uniform()
               : g.diameter_min_m;
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
};

/// Simple cubic lattice of spacing a filled x fastest, each site jittered.
std::vector<GrainInit> lattice_grains(const GeneratorSpec& g, Draws& draws) {
  std::vector<GrainInit> out;
  const double dmax = g.diameter_max_m;
  const Vec3 lo = g.region_lo_m, hi = g.region_hi_m;
  const double a = g.spacing_m > 0.0 ? g.spacing_m : 1.1 * dmax;
  if (a < dmax + 2.0 * g.jitter_m)
    throw ConfigError("/generator/spacing_m: must be at least the largest diameter plus twice jitter_m");
  const int nx = static_cast<int>(std::floor((hi.x - lo.x) / a));
  const int ny = static_cast<int>(std::floor((hi.y - lo.y) / a));
  const int nz = static_cast<int>(std::floor((hi.z - lo.z) / a));
  if (static_cast<std::int64_t>(nx) * ny * nz < g.count)
    throw ConfigError("/generator/count: the lattice region holds only " +
                      std::to_string(static_cast<std::int64_t>(nx) * ny * nz) + " sites, asked " +
                      std::to_string(g.count));
  auto jit = [&] { return g.jitter_m * (2.0 * draws.uniform() - 1.0); };
  for (int k = 0; k < nz && static_cast<std::int64_t>(out.size()) < g.count; ++k)
    for (int jy = 0; jy < ny && static_cast<std::int64_t>(out.size()) < g.count; ++jy)
      for (int i = 0; i < nx && static_cast<std::int64_t>(out.size()) < g.count; ++i) {
        GrainInit gi;
        gi.radius_m = 0.5 * draws.diameter(g);
        gi.position_m = {lo.x + (i + 0.5) * a + jit(), lo.y + (jy + 0.5) * a + jit(),
                         lo.z + (k + 0.5) * a + jit()};
        gi.velocity_m_s = g.velocity_m_s;
        out.push_back(gi);
      }
  return out;
}

/// Cells of side about the largest diameter over the region, each listing the grains placed
/// in it, so an overlap test looks at the 27 cells around a point only.
class InsertionGrid {
 public:
  InsertionGrid(const Vec3& lo, const Vec3& hi, double cell)
      : lo_(lo), hi_(hi),
        n_{std::max(1, static_cast<int>((hi.x - lo.x) / cell)),
           std::max(1, static_cast<int>((hi.y - lo.y) / cell)),
           std::max(1, static_cast<int>((hi.z - lo.z) / cell))},
        cells_(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]) {}

  void cell_of(const Vec3& p, int c[3]) const {
    const double q[3] = {(p.x - lo_.x) / (hi_.x - lo_.x) * n_[0], (p.y - lo_.y) / (hi_.y - lo_.y) * n_[1],
                         (p.z - lo_.z) / (hi_.z - lo_.z) * n_[2]};
    for (int a = 0; a < 3; ++a) c[a] = std::min(std::max(static_cast<int>(q[a]), 0), n_[a] - 1);
  }

  /// Whether a grain of radius r at p (in cell c) overlaps one of placed.
  bool overlaps(const int c[3], const Vec3& p, double r, const std::vector<GrainInit>& placed) const {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx, y = c[1] + dy, z = c[2] + dz;
          if (x < 0 || y < 0 || z < 0 || x >= n_[0] || y >= n_[1] || z >= n_[2]) continue;
          for (std::size_t k : cells_[index(x, y, z)]) {
            const Vec3 d = p - placed[k].position_m;
            const double rs = r + placed[k].radius_m;
            if (dot(d, d) < rs * rs) return true;
          }
        }
    return false;
  }

  void add(const int c[3], std::size_t grain) { cells_[index(c[0], c[1], c[2])].push_back(grain); }

 private:
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + x;
  }

  Vec3 lo_, hi_;
  int n_[3];
  std::vector<std::vector<std::size_t>> cells_;
};

/// Random sequential insertion with overlap rejection.
std::vector<GrainInit> random_grains(const GeneratorSpec& g, Draws& draws) {
  std::vector<GrainInit> out;
  const Vec3 lo = g.region_lo_m, hi = g.region_hi_m;
  InsertionGrid grid(lo, hi, g.diameter_max_m);
  const std::int64_t max_tries = 1000 * g.count + 100000;
  std::int64_t tries = 0;
  while (static_cast<std::int64_t>(out.size()) < g.count) {
    if (++tries > max_tries)
      throw ConfigError("/generator/count: could place only " + std::to_string(out.size()) + " of " +
                        std::to_string(g.count) + " non-overlapping grains in the region");
    const double r = 0.5 * draws.diameter(g);
    if (2 * r > hi.x - lo.x || 2 * r > hi.y - lo.y || 2 * r > hi.z - lo.z)
      throw ConfigError("/generator/region_hi_m: the region is smaller than a grain");
    const Vec3 p{lo.x + r + (hi.x - lo.x - 2 * r) * draws.uniform(),
                 lo.y + r + (hi.y - lo.y - 2 * r) * draws.uniform(),
                 lo.z + r + (hi.z - lo.z - 2 * r) * draws.uniform()};
    int c[3];
    grid.cell_of(p, c);
    if (grid.overlaps(c, p, r, out)) continue;
    GrainInit gi;
    gi.radius_m = r;
    gi.position_m = p;
    gi.velocity_m_s = g.velocity_m_s;
    grid.add(c, out.size());
    out.push_back(gi);
  }
  return out;
}

}  // namespace

GeneratorSpec parse_generator(const json& j, const std::string& pointer) {
  check_keys(j, pointer,
             {"kind", "count", "diameter_m", "diameter_range_m", "region_lo_m", "region_hi_m", "seed",
              "spacing_m", "jitter_m", "velocity_m_s"});
  GeneratorSpec g;
  g.kind = get_choice(j, pointer, "kind", 0, {"random", "lattice"}) == 0 ? GeneratorSpec::Kind::random
                                                                        : GeneratorSpec::Kind::lattice;
  required(j, pointer, "count", "an integer in [1, " + std::to_string(kMaxGeneratedGrains) + "]");
  g.count = get_int(j, pointer, "count", 0, 1, kMaxGeneratedGrains);
  parse_diameters(j, pointer, g);
  parse_region(j, pointer, g);
  g.seed = static_cast<std::uint64_t>(
      get_int(j, pointer, "seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  g.spacing_m = get_number(j, pointer, "spacing_m", 0.0, kGeneratorLength_m, "m");
  g.jitter_m = get_number(j, pointer, "jitter_m", 0.0, kGeneratorLength_m, "m");
  g.velocity_m_s = get_vec3(j, pointer, "velocity_m_s", {});
  return g;
}

std::vector<GrainInit> generate_grains(const GeneratorSpec& g) {
  Draws draws(g.seed);
  return g.kind == GeneratorSpec::Kind::lattice ? lattice_grains(g, draws) : random_grains(g, draws);
}

}  // namespace entrain::dem
