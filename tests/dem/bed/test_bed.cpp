// Bed procedure and bed cache: a small bed (a few hundred grains) built once per test binary.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "dem/bed/bed_builder.hpp"
#include "dem/bed/bed_cache.hpp"
#include "dem/bed/bed_metrics.hpp"
#include "dem/core/error.hpp"

using namespace entrain::dem;
using namespace entrain::dem::bed;

namespace {

BedSpec small_spec() {
  BedSpec s;
  s.box_x_d = 8.0;
  s.box_y_d = 8.0;
  s.box_z_d = 20.0;
  s.grain_count = 600;
  s.insert_height_d = 18.0;
  s.seed = 7;
  return s;
}

std::string temp_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("entrain-exp-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p.string();
}

}  // namespace

TEST(BedMetrics, SphereSlabVolumeAndSolidFraction) {
  const double r = 1.0;
  EXPECT_NEAR(sphere_slab_volume(0.0, r, -2.0, 2.0), 4.0 / 3.0 * M_PI, 1e-12);
  EXPECT_NEAR(sphere_slab_volume(0.0, r, 0.0, 2.0), 2.0 / 3.0 * M_PI, 1e-12);
  // cap of height h = 0.5: pi h^2 (3r - h) / 3
  EXPECT_NEAR(sphere_slab_volume(0.0, r, 0.5, 5.0), M_PI * 0.25 * 2.5 / 3.0, 1e-12);
  EXPECT_EQ(sphere_slab_volume(0.0, r, 1.5, 5.0), 0.0);
  // Simple cubic lattice of touching spheres: solid fraction pi / 6, coordination 6.
  Packing p;
  p.lx_m = p.ly_m = 4.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 6; ++k) {
        p.x.push_back(i + 0.5);
        p.y.push_back(j + 0.5);
        p.z.push_back(k + 0.5);
        p.r.push_back(0.5 + 1e-9);
      }
  EXPECT_NEAR(solid_fraction(p, 1.0, 5.0), M_PI / 6.0, 1e-6);
  EXPECT_NEAR(mean_coordination(p, 1.0, 5.0), 6.0, 1e-12);
  EXPECT_NEAR(mean_coordination(p, 0.0, 0.9), 5.0, 1e-12);  // bottom layer has no floor partner
  // half the bulk pi/6 is reached where pi (1/4 - t^2) = pi/12: t = 0.408 above the top centres
  EXPECT_NEAR(surface_height(p, 1.0), 5.5 + std::sqrt(0.25 - 1.0 / 12.0), 0.051);
}

class SmallBed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Shared by the test processes of this build (ctest runs each test in its own process):
    // the first builds the bed, the others reuse it, which also exercises the cache.
    dir_ = new std::string(ENTRAIN_EXP_TEST_CACHE);
    const auto t0 = std::chrono::steady_clock::now();
    bed_ = new CachedBed(get_or_build_bed(small_spec(), *dir_));
    build_wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  static void TearDownTestSuite() {
    delete bed_;
    delete dir_;
  }
  static std::string* dir_;
  static CachedBed* bed_;
  static double build_wall_s_;
};
std::string* SmallBed::dir_ = nullptr;
CachedBed* SmallBed::bed_ = nullptr;
double SmallBed::build_wall_s_ = 0.0;

TEST_F(SmallBed, IsCalmTrimmedAndMeasured) {
  const BedStats& s = bed_->stats;
  const double d = small_spec().diameter_m;
  EXPECT_TRUE(bed_->from_cache || bed_->rebuild_reason == "absent");
  RecordProperty("build_wall_s", std::to_string(build_wall_s_));
  // 600 grains over 8d x 8d: about 8.4 d of packing, so H0 comes from the bed (from_bed rule).
  EXPECT_LT(s.h0_m, 12.0 * d);
  EXPECT_NEAR(s.h0_m, s.surface_first_calm_m - d, 1e-12);
  EXPECT_GT(s.trimmed_total, 0);
  EXPECT_EQ(s.grains + s.trimmed_total, 600);
  // Frictional random packing: porosity 0.36-0.48, coordination 3.5-6.5.
  EXPECT_GT(s.porosity, 0.33);
  EXPECT_LT(s.porosity, 0.5);
  EXPECT_GT(s.coordination, 3.5);
  EXPECT_LT(s.coordination, 6.5);
  EXPECT_NEAR(s.h_bed_m, s.h0_m - s.porosity * d, 1e-15);
  // Loaded bed is calm and every grain top lies at or below H0.
  Engine e = Engine::load_state(bed_->state_path);
  EXPECT_EQ(static_cast<std::int64_t>(e.size()), s.grains);
  EXPECT_LT(e.max_speed_m_s(), 1e-12);
  for (std::size_t i = 0; i < e.size(); ++i)
    EXPECT_LE(e.particles().z[i] + e.particles().radius[i], s.h0_m + 1e-12);
}

TEST_F(SmallBed, CacheReusesOnlyTheSameKeyAndRebuildsCorruptFiles) {
  const BedSpec spec = small_spec();
  EXPECT_EQ(check_cached_bed(spec, *dir_), "");
  const CachedBed again = get_or_build_bed(spec, *dir_);
  EXPECT_TRUE(again.from_cache);
  EXPECT_EQ(again.state_path, bed_->state_path);
  EXPECT_DOUBLE_EQ(again.stats.porosity, bed_->stats.porosity);

  // Every parameter that shapes the bed changes the key.
  std::vector<BedSpec> variants(10, spec);
  variants[0].seed = 8;
  variants[1].material.friction = 0.31;
  variants[2].diameter_m = 300e-6;
  variants[3].grain_count = 601;
  variants[4].box_x_d = 9.0;
  variants[5].material.youngs_modulus_Pa = 2e6;
  variants[6].calm_threshold = 1e-3;
  variants[7].h0_rule = H0Rule::fixed;
  variants[8].material.density_kg_m3 = 910.0;
  variants[9].dt_fraction = 0.04;
  for (const BedSpec& v : variants) {
    EXPECT_NE(bed_key_hash(v), bed_key_hash(spec));
    EXPECT_EQ(check_cached_bed(v, *dir_), "absent");
  }

  // Corruptions of a copy of the cache: truncation, a flipped byte, a foreign record.
  const std::string copy = temp_dir("bed-copy");
  std::filesystem::copy(*dir_, copy);
  const std::string stem = copy + "/bed-" + bed_key_hash(spec);
  const auto size = std::filesystem::file_size(stem + ".state");
  std::filesystem::resize_file(stem + ".state", size - 7);
  EXPECT_EQ(check_cached_bed(spec, copy), "size mismatch");
  std::filesystem::copy_file(bed_->state_path, stem + ".state",
                             std::filesystem::copy_options::overwrite_existing);
  {
    std::fstream f(stem + ".state", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    char c = 0;
    f.seekg(static_cast<std::streamoff>(size / 2));
    f.get(c);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put(static_cast<char>(c ^ 0x5a));
  }
  EXPECT_EQ(check_cached_bed(spec, copy), "checksum mismatch");
  {
    std::ofstream m(stem + ".json");
    m << "{\"key\": \"something else\"";
  }
  EXPECT_EQ(check_cached_bed(spec, copy), "record unreadable");
  std::filesystem::remove_all(copy);
}

TEST(BedSpecValidation, NamesTheField) {
  BedSpec s = small_spec();
  s.grain_count = 0;
  try {
    validate_bed_spec(s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bed.grain_count"), std::string::npos);
  }
  s = small_spec();
  s.dt_fraction = 0.5;
  EXPECT_THROW(validate_bed_spec(s), ConfigError);
  s = small_spec();
  s.h0_d = 30.0;  // above the box
  EXPECT_THROW(validate_bed_spec(s), ConfigError);
}

// Sleeping grains in the calm phases (BedSpec::sleep): the bed built is a calm bed like the one
// built without (same procedure, packing within the spread of beds), every grain awake, and it
// stays calm when run on; the calm phases integrate fewer grains.
TEST_F(SmallBed, SleepingGrainsInTheCalmPhasesBuildAValidCalmBedForLess) {
  BedSpec spec = small_spec();
  spec.sleep.enabled = true;
  EXPECT_NE(bed_key(spec), bed_key(small_spec()));  // a bed of its own in the cache
  BedStats st;
  Engine e = build_bed(spec, st);
  const BedStats& off = bed_->stats;
  const double d = spec.diameter_m;
  EXPECT_EQ(e.skip_resting_pairs(), false);
  for (std::uint8_t f : e.particles().frozen) ASSERT_EQ(f, 0);
  EXPECT_LT(e.max_speed_m_s(), 1e-12);
  EXPECT_NEAR(st.h0_m, off.h0_m, 0.5 * d);
  EXPECT_NEAR(st.porosity, off.porosity, 0.02);
  EXPECT_NEAR(st.coordination, off.coordination, 0.3);
  EXPECT_NEAR(st.h_bed_m, off.h_bed_m, 0.5 * d);
  EXPECT_LT(st.particle_steps, off.particle_steps);
  RecordProperty("particle_steps_ratio", std::to_string(st.particle_steps / off.particle_steps));
  // Run on for two sqrt(d / g) with nothing changed: it stays calm (the grains woke with an
  // imbalance below the wake tolerance, taken up elastically).
  const double t_ref = std::sqrt(d / spec.gravity_m_s2);
  e.run(static_cast<std::int64_t>(2.0 * t_ref / e.dt_s()));
  const double v_ref = std::sqrt(spec.gravity_m_s2 * d);
  double v_max = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const ParticleStore& p = e.particles();
    if (p.z[i] <= d) continue;  // the floor layer's rollers, as the calm test leaves them
    v_max = std::max(v_max, std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]));
  }
  EXPECT_LT(v_max / v_ref, spec.calm_threshold);
}
