// The vectorised pair pass (every ISA this CPU has) against the reference scalar kernel: on an
// agitated, compressed, polydisperse periodic bed the whole state agrees bit for bit after
// hundreds of steps, for every effect set and for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

Engine agitated_bed(bool rotation, bool friction, int threads, PairKernel kernel) {
  EngineConfig c;
  c.box.lo = {0, 0, 0};
  c.box.hi = {6 * kD, 6 * kD, 8 * kD};
  c.box.z_lo = Boundary::wall;
  c.box.z_hi = Boundary::wall;
  c.effects.gravity = true;
  c.effects.rotation = rotation;
  c.effects.friction = friction;
  c.threads = threads;
  Engine e(c);
  EXPECT_TRUE(e.set_pair_kernel(kernel));
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 330; ++k) {
    GrainInit g;
    g.radius_m = kR * (0.8 + 0.4 * u(rng));
    g.position_m = {6 * kD * u(rng), 6 * kD * u(rng), kD * (0.5 + 7.0 * u(rng))};
    // Fast, spinning grains: contacts open and close, and many slide at the Coulomb cap.
    g.velocity_m_s = {0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5)};
    g.angular_velocity_rad_s = {2000 * (u(rng) - 0.5), 2000 * (u(rng) - 0.5), 2000 * (u(rng) - 0.5)};
    e.add_grain(g);
  }
  e.relax_overlaps(0.04, 50);  // dense, with overlaps up to 4% of d
  return e;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_same_state(const Engine& a, const Engine& b, const std::string& what) {
  const ParticleStore& p = a.particles();
  const ParticleStore& q = b.particles();
  ASSERT_EQ(p.id, q.id) << what;
  const std::vector<double> ParticleStore::*fields[] = {
      &ParticleStore::x,  &ParticleStore::y,  &ParticleStore::z,  &ParticleStore::vx,
      &ParticleStore::vy, &ParticleStore::vz, &ParticleStore::wx, &ParticleStore::wy,
      &ParticleStore::wz, &ParticleStore::fx, &ParticleStore::fy, &ParticleStore::fz,
      &ParticleStore::tx, &ParticleStore::ty, &ParticleStore::tz};
  for (auto f : fields) EXPECT_TRUE(same_bits(p.*f, q.*f)) << what;
  const auto ca = a.contacts(), cb = b.contacts();
  ASSERT_EQ(ca.size(), cb.size()) << what;
  std::size_t differ = 0;
  for (std::size_t k = 0; k < ca.size(); ++k)
    differ += ca[k].id_a != cb[k].id_a || ca[k].id_b != cb[k].id_b ||
              std::memcmp(&ca[k].normal_force_N, &cb[k].normal_force_N, sizeof(double)) != 0;
  EXPECT_EQ(differ, 0u) << what;
  EXPECT_EQ(a.elastic_energy_J(), b.elastic_energy_J()) << what;  // includes the histories
}

TEST(PairKernels, VectorisedPassesAgreeBitForBitWithScalar) {
  int compared = 0;
  for (int threads : {1, 2}) {
    for (bool rot : {false, true}) {
      for (bool fric : {false, true}) {
        Engine ref = agitated_bed(rot, fric, threads, PairKernel::scalar);
        ASSERT_EQ(ref.pair_kernel_name(), "scalar");
        ref.run(300);
        // A dense bed in motion: far more contacts than grains.
        EXPECT_GT(ref.contact_count(), ref.size());
        for (PairKernel k : {PairKernel::baseline, PairKernel::avx2, PairKernel::avx512}) {
          Engine probe(ref.config());
          if (!probe.set_pair_kernel(k)) continue;  // this CPU lacks the ISA
          Engine e = agitated_bed(rot, fric, threads, k);
          e.run(300);
          const std::string what = e.pair_kernel_name() + " rot=" + std::to_string(rot) +
                                   " fric=" + std::to_string(fric) +
                                   " threads=" + std::to_string(threads);
          expect_same_state(ref, e, what);
          ++compared;
        }
      }
    }
  }
  EXPECT_GE(compared, 8);  // at least the baseline pass for every set and both thread counts
}

// Bonded scenes keep the scalar kernel whatever is asked.
TEST(PairKernels, BondsUseTheScalarKernel) {
  EngineConfig c = free_space();
  c.effects.bonds = true;
  Engine e(c);
  e.set_pair_kernel(PairKernel::automatic);
  EXPECT_EQ(e.pair_kernel_name(), "scalar");
  c.effects.bonds = false;
  Engine f(c);
  EXPECT_NE(f.pair_kernel_name(), "scalar");
}

}  // namespace
}  // namespace entrain::dem
