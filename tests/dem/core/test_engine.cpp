// Engine mechanics: calm bed, time-step rule and refusal, skin detection, state resume,
// effect switches, frozen grains, adding/removing grains, threads, scene validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <random>

#include "dem/scene/scene.hpp"
#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

constexpr double kG = 9.8;

EngineConfig bed_box(double nx_d, double ny_d, double nz_d) {
  EngineConfig c;
  c.box.lo = {0, 0, 0};
  c.box.hi = {nx_d * kD, ny_d * kD, nz_d * kD};
  c.box.z_lo = Boundary::wall;
  c.box.z_hi = Boundary::reflect;
  return c;
}

void add_random_grains(Engine& e, int n, double zlo_d, double zhi_d, std::uint64_t seed, double poly = 0.0) {
  GeneratorSpec g;
  g.count = n;
  g.diameter_min_m = kD * (1.0 - poly);
  g.diameter_max_m = kD * (1.0 + poly);
  const Box& b = e.config().box;
  g.region_lo_m = {b.lo.x, b.lo.y, zlo_d * kD};
  g.region_hi_m = {b.hi.x, b.hi.y, zhi_d * kD};
  g.seed = seed;
  for (const auto& gi : generate_grains(g)) e.add_grain(gi);
}

// A small bed deposited and calmed (v_max / sqrt(g d) < 2e-3, the seed's criterion) stays calm
// for 1e5 further steps: no creep, no spontaneous motion.
TEST(CalmBed, StaysCalmOver1e5Steps) {
  EngineConfig cfg = bed_box(4, 4, 12);
  cfg.time_step.fraction = 0.1;
  Engine e(cfg);
  add_random_grains(e, 60, 0.5, 8, 3);
  const double calm = 2e-3 * std::sqrt(kG * kD);
  int k = 0;
  while (e.max_speed_m_s() >= calm || k < 5) {
    e.run(5000);
    ASSERT_LT(++k, 60) << "bed did not calm";
  }
  const auto& p = e.particles();
  std::vector<double> z0(e.size());
  std::vector<std::uint64_t> ids(p.id.begin(), p.id.end());
  for (std::size_t i = 0; i < ids.size(); ++i) z0[i] = p.z[e.index_of(ids[i])];
  double vmax = 0.0;
  for (int s = 0; s < 100000; ++s) {
    e.step();
    if (s % 1000 == 0) vmax = std::max(vmax, e.max_speed_m_s());
  }
  EXPECT_LT(vmax, calm);
  double drift = 0.0;
  for (std::size_t i = 0; i < ids.size(); ++i) drift = std::max(drift, std::fabs(p.z[e.index_of(ids[i])] - z0[i]));
  EXPECT_LT(drift, 1e-3 * kD);
  EXPECT_GT(e.contact_count(), 60u);  // it is a bed, not a gas
}

TEST(TimeStep, FractionOfContactTime) {
  EngineConfig cfg = free_space();
  cfg.time_step.fraction = 0.05;
  Engine e(cfg);
  e.add_grain({kR, {0, 0, 0}, {}, {}});
  e.add_grain({3 * kR, {1e-3, 0, 0}, {}, {}});
  const double m = grain_mass(kD, 2650), k = common::kPi * kD * 1e6 / 4;
  const double tc = common::kPi * std::sqrt(0.5 * m / k);  // lightest pair, no walls
  EXPECT_NEAR(e.contact_time_s(), tc, 1e-12 * tc);
  EXPECT_NEAR(e.dt_s(), 0.05 * tc, 1e-12 * tc);
  EXPECT_NEAR(tc, 1.8674e-5, 1e-8);  // 200 um sand, E = 1 MPa (reference value)
}

TEST(TimeStep, OverLargeRefusedUnlessForced) {
  EngineConfig cfg = free_space();
  cfg.time_step.dt_s = 1e-5;  // 0.54 t_c
  Engine e(cfg);
  e.add_grain({kR, {0, 0, 0}, {}, {}});
  try {
    e.step();
    FAIL() << "over-large dt accepted";
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("time_step.dt_s"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("stable bound"), std::string::npos) << err.what();
  }
  cfg.time_step.force = true;
  Engine f(cfg);
  f.add_grain({kR, {0, 0, 0}, {}, {}});
  EXPECT_NO_THROW(f.step());
  EngineConfig bad = free_space();
  bad.time_step.fraction = 0.3;
  EXPECT_THROW(Engine{bad}, ConfigError);
}

TEST(Skin, GrainOutrunningSkinDetected) {
  EngineConfig cfg = free_space();
  cfg.skin_m = 1e-6;
  Engine e(cfg);
  e.add_grain({kR, {0, 0, 0}, {2.0, 0, 0}, {}});  // 2 m/s * 0.93 us = 1.9 um > skin
  try {
    e.step();
    FAIL() << "not detected";
  } catch (const RuntimeError& err) {
    EXPECT_NE(std::string(err.what()).find("skin"), std::string::npos);
  }
}

// A compressed, slightly disordered lattice with random velocities: contacts, friction and
// bonds from the first step, without a costly settling phase.
Engine packed_scene(int threads) {
  EngineConfig cfg = bed_box(5, 5, 10);
  cfg.threads = threads;
  cfg.effects.bonds = true;
  cfg.bond_strength_N = 20 * grain_mass(kD, 2650) * kG;
  Engine e(cfg);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = 0.999 * kD;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) {
        const double r = kR * (1.0 + 0.002 * u(rng));
        e.add_grain({r, {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)}, {}});
      }
  return e;
}

bool same_state(const Engine& a, const Engine& b) {
  const auto& p = a.particles();
  const auto& q = b.particles();
  if (p.size() != q.size()) return false;
  auto eq = [](const std::vector<double>& u, const std::vector<double>& v) {
    return std::memcmp(u.data(), v.data(), u.size() * sizeof(double)) == 0;
  };
  return p.id == q.id && eq(p.x, q.x) && eq(p.y, q.y) && eq(p.z, q.z) && eq(p.vx, q.vx) &&
         eq(p.vy, q.vy) && eq(p.vz, q.vz) && eq(p.wx, q.wx) && eq(p.wy, q.wy) && eq(p.wz, q.wz) &&
         eq(p.fx, q.fx) && eq(p.tz, q.tz) && a.time_s() == b.time_s() && a.bond_count() == b.bond_count() &&
         a.broken_bonds().size() == b.broken_bonds().size();
}

TEST(State, ResumeIsBitIdentical) {
  for (int threads : {1, 2}) {
    Engine a = packed_scene(threads);
    a.run(200);
    EXPECT_GT(a.form_bonds(), 100u) << a.contact_count();
    a.run(300);
    const std::string path = ::testing::TempDir() + "dem_state_" + std::to_string(threads) + ".bin";
    a.save_state(path);
    Engine b = Engine::load_state(path);
    EXPECT_TRUE(same_state(a, b));
    a.run(500);
    b.run(500);
    EXPECT_TRUE(same_state(a, b)) << threads << " threads";
    EXPECT_GT(a.bond_count(), 0u);
    std::remove(path.c_str());
  }
}

// Identical engines write identical state files, byte for byte, whatever the memory their
// configuration was built in held: the raw-written structs have no implicit padding (padding
// bytes, e.g. in Box, would make two identical beds' state hashes differ).
TEST(State, IdenticalEnginesWriteIdenticalBytes) {
  auto bytes_of = [](const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    std::string b;
    char buf[4096];
    for (std::size_t n; f && (n = std::fread(buf, 1, sizeof buf, f)) > 0;) b.append(buf, n);
    if (f) std::fclose(f);
    return b;
  };
  std::string first;
  for (unsigned char fill : {0x00, 0xAB}) {
    // The box built in storage that held `fill`, then copied byte for byte into the
    // configuration (as a byte-wise copy or a reused heap block would carry it).
    alignas(Box) unsigned char raw[sizeof(Box)];
    std::memset(raw, fill, sizeof raw);
    EngineConfig cfg = bed_box(5, 5, 10);
    Box* box = new (raw) Box;
    box->lo = cfg.box.lo;
    box->hi = cfg.box.hi;
    std::memcpy(static_cast<void*>(&cfg.box), raw, sizeof(Box));
    Engine e(cfg);
    for (int i = 0; i < 3; ++i) e.add_grain({kR, {(i + 0.5) * 1.2 * kD, 0.5 * kD, kR}, {}, {}});
    e.run(10);
    const std::string path = ::testing::TempDir() + "dem_state_bytes.bin";
    e.save_state(path);
    const std::string b = bytes_of(path);
    std::remove(path.c_str());
    ASSERT_FALSE(b.empty());
    if (first.empty()) first = b;
    else EXPECT_TRUE(b == first) << "state files of identical engines differ";
  }
}

TEST(State, CorruptFileRefused) {
  const std::string path = ::testing::TempDir() + "dem_state_bad.bin";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  std::fputs("not a state", f);
  std::fclose(f);
  EXPECT_THROW(Engine::load_state(path), RuntimeError);
  EXPECT_THROW(Engine::load_state(path + ".missing"), RuntimeError);
  Engine a = packed_scene(1);
  a.run(10);
  a.save_state(path);
  std::FILE* g = std::fopen(path.c_str(), "r+b");
  std::fseek(g, 0, SEEK_END);
  const long n = std::ftell(g);
  std::fclose(g);
  std::vector<char> buf(static_cast<std::size_t>(n / 2));
  g = std::fopen(path.c_str(), "rb");
  ASSERT_EQ(std::fread(buf.data(), 1, buf.size(), g), buf.size());
  std::fclose(g);
  g = std::fopen(path.c_str(), "wb");
  std::fwrite(buf.data(), 1, buf.size(), g);
  std::fclose(g);
  EXPECT_THROW(Engine::load_state(path), RuntimeError);  // truncated
  std::remove(path.c_str());
}

TEST(Threads, TwoThreadsAgreeWithOne) {
  Engine a = packed_scene(1), b = packed_scene(2);
  a.run(400);
  b.run(400);
  ASSERT_EQ(a.particles().id, b.particles().id);
  EXPECT_LT(max_height_difference(a, b), 1e-9 * kD);
  EXPECT_NEAR(a.kinetic_energy_J(), b.kinetic_energy_J(), 1e-9 * a.kinetic_energy_J());
}

// Grain b hits a along x while sliding along y: with friction off nothing but the (slightly
// tilted) normal force acts, so v_y barely changes and no spin appears; with friction on and
// rotation off the slip is braked and omega stays exactly zero.
TEST(Effects, RotationOffKeepsOmegaZeroFrictionOffNoTangentialForce) {
  for (bool rot : {false, true}) {
    EngineConfig cfg = free_space();
    cfg.effects.rotation = rot;
    cfg.effects.friction = !rot;
    Engine e(cfg);
    const auto a = e.add_grain({kR, {-kR - 1e-6, 0, 0}, {0.2, 0, 0}, {}});
    const auto b = e.add_grain({kR, {kR + 1e-6, 0, 0}, {-0.2, 0.05, 0}, {}});
    e.run(3000);
    const auto& p = e.particles();
    const std::size_t i = e.index_of(b), k = e.index_of(a);
    EXPECT_GT(p.vx[i], 0.0);  // they did collide
    for (std::size_t q : {i, k}) {
      EXPECT_EQ(p.wx[q], 0.0);
      EXPECT_EQ(p.wy[q], 0.0);
      EXPECT_EQ(p.wz[q], 0.0);
    }
    const double dvy = 0.05 - p.vy[i];
    if (rot) EXPECT_LT(std::fabs(dvy), 0.003);   // friction off
    else EXPECT_GT(std::fabs(dvy), 0.005);       // friction on
  }
}

TEST(Frozen, FrozenGrainStaysAndActsAsPartner) {
  EngineConfig cfg = free_space();
  Engine e(cfg);
  const auto a = e.add_grain({kR, {0, 0, 0}, {}, {}, true});
  const auto b = e.add_grain({kR, {-kD - 1e-6, 0, 0}, {0.1, 0, 0}, {}});
  e.run(3000);
  const auto& p = e.particles();
  EXPECT_EQ(p.x[e.index_of(a)], 0.0);
  EXPECT_EQ(p.vx[e.index_of(a)], 0.0);
  EXPECT_LT(p.vx[e.index_of(b)], -0.05);  // bounced off it
  e.set_frozen(a, false);
  e.set_velocity(a, {0.1, 0, 0});
  e.run(10);
  EXPECT_GT(p.x[e.index_of(a)], 0.0);
}

TEST(Grains, AddRemoveBetweenStepsKeepsOthers) {
  EngineConfig cfg = bed_box(5, 5, 10);
  Engine e(cfg);
  add_random_grains(e, 60, 0.5, 6, 9);
  e.run(15000);
  const std::size_t c0 = e.contact_count();
  std::vector<std::uint64_t> top;
  const auto& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.z[i] > 3 * kD) top.push_back(p.id[i]);
  ASSERT_FALSE(top.empty());
  e.remove_grains(top);
  EXPECT_FALSE(e.contains(top[0]));
  EXPECT_THROW(e.index_of(top[0]), ConfigError);
  EXPECT_LE(e.contact_count(), c0);
  const auto id = e.add_grain({kR, {kD, kD, 8 * kD}, {}, {}});
  EXPECT_EQ(e.size(), 61 - top.size());
  EXPECT_THROW(e.add_grain({kR, {0, 0, 0}, {}, {}, false, id}), ConfigError);
  EXPECT_THROW(e.add_grain({-1.0, {0, 0, 0}, {}, {}}), ConfigError);
  e.run(2000);
  EXPECT_LT(p.z[e.index_of(id)], 8 * kD);  // falling
}

TEST(Scene, UnknownKeysAndBadValuesNameTheField) {
  using nlohmann::json;
  const json base = json::parse(R"({
    "box": {"lo_m": [0,0,0], "hi_m": [0.002,0.002,0.004]},
    "grains": [{"radius_m": 1e-4, "position_m": [0.001,0.001,0.001]}],
    "duration": {"steps": 10}})");
  EXPECT_NO_THROW(parse_scene(base));
  auto msg = [&](const char* patch) {
    json j = base;
    j.merge_patch(json::parse(patch));
    try {
      parse_scene(j);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(msg(R"({"material": {"frictoin": 0.3}})").find("/material/frictoin"), std::string::npos);
  EXPECT_NE(msg(R"({"material": {"friction": -1}})").find("/material/friction"), std::string::npos);
  EXPECT_NE(msg(R"({"box": {"x": "sideways"}})").find("/box/x"), std::string::npos);
  EXPECT_NE(msg(R"({"time_step": {"fraction": 0.5}})").find("/time_step/fraction"), std::string::npos);
  EXPECT_NE(msg(R"({"effects": {"drag": true}})").find("/effects/drag"), std::string::npos);
  EXPECT_NE(msg(R"({"speed": 1})").find("/speed"), std::string::npos);
  EXPECT_NE(msg(R"({"effects": {"bonds": true}})").find("/effects/bonds"), std::string::npos);
  EXPECT_NE(msg(R"({"duration": {"steps": -3}})").find("/duration/steps"), std::string::npos);
  EXPECT_NE(msg(R"({"box": {"z_lo": "periodic"}})").find("/box/z_lo"), std::string::npos);
  // Reusable pieces for other commands.
  EXPECT_DOUBLE_EQ(parse_material(json::parse(R"({"density_kg_m3": 910})"), "/m").density_kg_m3, 910.0);
  EXPECT_THROW(parse_box(json::parse(R"({"lo_m": [0,0,0]})"), "/b"), ConfigError);
}

TEST(Scene, GeneratorAndBondStrengthInWeights) {
  using nlohmann::json;
  const json j = json::parse(R"({
    "box": {"lo_m": [0,0,0], "hi_m": [0.002,0.002,0.004]},
    "effects": {"bonds": true}, "bonds": {"strength_G": 10},
    "generator": {"kind": "random", "count": 100, "diameter_m": 2e-4,
                  "region_lo_m": [0,0,0], "region_hi_m": [0.002,0.002,0.004], "seed": 4},
    "duration": {"time_s": 1e-4}})");
  const Scene s = parse_scene(j);
  EXPECT_EQ(s.grains.size(), 100u);
  Engine e = make_engine(s);
  EXPECT_NEAR(e.config().bond_strength_N, 10 * grain_mass(kD, 2650) * kG, 1e-18);
  EXPECT_EQ(e.contact_count(), 0u);  // non-overlapping insertion
}

}  // namespace
}  // namespace entrain::dem
