// Resting pairs (Engine::set_skip_resting_pairs): with half of a bed frozen, skipping the pairs
// of two frozen grains gives every grain the force the full evaluation gives (up to summation
// order), leaves the unfrozen grains' motion bit for bit unchanged on one thread, and keeps the
// tangential history of every pair through freeze, rebuild and thaw.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

/// A polydisperse bed poured into a periodic 6 d x 6 d box on a floor and left to settle part
/// way (grains still move, contacts carry tangential history).
Engine settling_bed(int threads) {
  EngineConfig c;
  c.box.lo = {0, 0, 0};
  c.box.hi = {6 * kD, 6 * kD, 12 * kD};
  c.box.z_lo = Boundary::wall;
  c.box.z_hi = Boundary::reflect;
  c.threads = threads;
  Engine e(c);
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    GrainInit g;
    g.radius_m = kR * (0.8 + 0.4 * u(rng));
    g.position_m = {6 * kD * u(rng), 6 * kD * u(rng), kD * (0.5 + 9.0 * u(rng))};
    e.add_grain(g);
  }
  e.relax_overlaps(0.02, 100);
  e.run(2500);
  return e;
}

/// Bonds every contact, far stronger than every load here: no bond breaks.
void bond_all(Engine& e) {
  Effects eff = e.config().effects;
  eff.bonds = true;
  e.set_effects(eff);
  e.set_bond_strength(1.0);
  e.form_bonds();
}

/// Freezes the grains whose centre lies above the median height (the floor's grains move).
void freeze_upper_half(Engine& e) {
  const ParticleStore& p = e.particles();
  std::vector<double> z = p.z;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const double median = z[z.size() / 2];
  std::vector<std::uint64_t> ids;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.z[i] > median) ids.push_back(p.id[i]);
  for (auto id : ids) e.set_frozen(id, true);
}

/// Two copies of one engine (through a state file).
std::pair<Engine, Engine> twins(const Engine& e, const std::string& name) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("entrain-resting-" + name + ".state")).string();
  e.save_state(path);
  Engine a = Engine::load_state(path);
  Engine b = Engine::load_state(path);
  std::filesystem::remove(path);
  return {std::move(a), std::move(b)};
}

double largest_force(const ParticleStore& p) {
  double f = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    f = std::max(f, std::sqrt(p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i] + p.fz[i] * p.fz[i]));
  return f;
}

TEST(RestingPairs, ForcesEqualTheFullEvaluation) {
  for (int threads : {1, 2}) {
    const Engine bed = settling_bed(threads);
    for (bool bonds : {false, true}) {
      const std::string what = std::string(bonds ? "bonded" : "cohesionless") + ", " +
                               std::to_string(threads) + " thread(s)";
      auto [full, skip] = twins(bed, "forces");
      if (bonds) {
        bond_all(full);
        bond_all(skip);
      }
      freeze_upper_half(full);
      freeze_upper_half(skip);
      skip.set_skip_resting_pairs(true);
      full.run(200);
      skip.run(200);
      const ParticleStore& p = full.particles();
      const ParticleStore& q = skip.particles();
      ASSERT_EQ(p.id, q.id) << what;
      // Frozen grains rest on moving ones: the evaluation has real work to match.
      EXPECT_GT(full.kinetic_energy_J(), 0.0) << what;
      const double tol = 1e-12 * largest_force(p);
      std::size_t frozen = 0, differ = 0, moved_differ = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        frozen += p.frozen[i];
        const double d = std::max({std::abs(p.fx[i] - q.fx[i]), std::abs(p.fy[i] - q.fy[i]),
                                   std::abs(p.fz[i] - q.fz[i])});
        differ += d > tol;
        const double r = p.radius[i];
        const double dt = std::max({std::abs(p.tx[i] - q.tx[i]), std::abs(p.ty[i] - q.ty[i]),
                                    std::abs(p.tz[i] - q.tz[i])});
        differ += dt > tol * r;
        if (!p.frozen[i] && threads == 1)
          moved_differ += p.x[i] != q.x[i] || p.vz[i] != q.vz[i] || p.fz[i] != q.fz[i];
      }
      EXPECT_GT(frozen, p.size() / 3) << what;
      EXPECT_EQ(differ, 0u) << what;
      // On one thread an unfrozen grain's pairs are summed in the same order: same bits.
      EXPECT_EQ(moved_differ, 0u) << what;
      EXPECT_EQ(full.bond_count(), skip.bond_count()) << what;
    }
  }
}

using PairKey = std::pair<std::uint64_t, std::uint64_t>;

std::map<PairKey, ContactInfo> contacts_by_ids(const Engine& e) {
  std::map<PairKey, ContactInfo> m;
  for (const ContactInfo& c : e.contacts())
    m[{std::min(c.id_a, c.id_b), std::max(c.id_a, c.id_b)}] = c;
  return m;
}

TEST(RestingPairs, HistoriesSurviveFreezeRebuildAndThaw) {
  auto [full, skip] = twins(settling_bed(1), "history");
  skip.set_skip_resting_pairs(true);
  for (Engine* e : {&full, &skip}) {
    freeze_upper_half(*e);
    e->run(50);
    // A rebuild that re-sorts the grains: moving a grain (to where it is) invalidates the list.
    const std::uint64_t rebuilds = e->stats().neighbour_rebuilds;
    const std::size_t i = 0;
    const ParticleStore& p = e->particles();
    e->set_position(p.id[i], {p.x[i], p.y[i], p.z[i]});
    e->run(50);
    EXPECT_GT(e->stats().neighbour_rebuilds, rebuilds);
  }
  // Thaw everything; the histories are compared before any step moves the thawed grains.
  std::vector<std::uint64_t> frozen;
  for (std::size_t i = 0; i < full.particles().size(); ++i)
    if (full.particles().frozen[i]) frozen.push_back(full.particles().id[i]);
  for (auto id : frozen) {
    full.set_frozen(id, false);
    skip.set_frozen(id, false);
  }
  const auto a = contacts_by_ids(full), b = contacts_by_ids(skip);
  ASSERT_EQ(a.size(), b.size());
  double hmax = 0.0;
  for (const auto& [k, c] : a) hmax = std::max(hmax, norm(c.tangential_spring_m));
  std::size_t sprung_resting = 0, differ = 0;
  const std::vector<std::uint64_t> sorted_frozen = [&] {
    auto v = frozen;
    std::sort(v.begin(), v.end());
    return v;
  }();
  auto was_frozen = [&](std::uint64_t id) {
    return std::binary_search(sorted_frozen.begin(), sorted_frozen.end(), id);
  };
  for (const auto& [k, c] : a) {
    const auto it = b.find(k);
    ASSERT_NE(it, b.end());
    const ContactInfo& d = it->second;
    differ += norm(c.tangential_spring_m - d.tangential_spring_m) > 1e-12 * hmax;
    differ += std::abs(c.normal_force_N - d.normal_force_N) > 1e-12 * std::abs(c.normal_force_N);
    sprung_resting += was_frozen(k.first) && was_frozen(k.second) && norm(c.tangential_spring_m) > 0.0;
  }
  EXPECT_GT(sprung_resting, 10u);  // resting pairs that carried a spring through it all
  EXPECT_EQ(differ, 0u);
  // And the thawed bed runs on as the fully evaluated one does, pair for pair.
  full.run(20);
  skip.run(20);
  ASSERT_EQ(full.particles().id, skip.particles().id);
  EXPECT_LT(max_height_difference(full, skip), 1e-9 * kD);
}

TEST(RestingPairs, FrozenGrainFeelsTheFloorWhenPairsAreSkipped) {
  EngineConfig c;
  c.box.lo = {0, 0, 0};
  c.box.hi = {6 * kD, 6 * kD, 6 * kD};
  c.box.z_lo = Boundary::wall;
  Engine e(c);
  GrainInit g;
  g.radius_m = kR;
  g.position_m = {3 * kD, 3 * kD, kR};
  const std::uint64_t id = e.add_grain(g);
  e.run(20000);  // settle onto the floor
  const double mg = e.particles().mass[0] * common::kGravity_m_s2;
  e.set_frozen(id, true);
  e.run(1);
  EXPECT_NEAR(e.particles().fz[0], -mg, 1e-9 * mg);  // today: a frozen grain skips the wall
  e.set_skip_resting_pairs(true);
  e.run(1);
  EXPECT_LT(std::abs(e.particles().fz[0]), 1e-3 * mg);  // its true imbalance: at rest
}

}  // namespace
}  // namespace entrain::dem
