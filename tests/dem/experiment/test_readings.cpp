// The options that change a reading of the seed's procedure (docs/physics.md (part 2),
// "Launch, ramp, porosity and window options"), on a few grains: the wind's ramp on the drag,
// the first broken bond of a bonded pair, and the parsing of the new fields (the runs on the
// small bed are in test_entrainment.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/constants.hpp"
#include "dem/core/error.hpp"
#include "dem/experiment/aero_drag.hpp"
#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/bond_tally.hpp"
#include "dem/experiment/case_json.hpp"
#include "dem/experiment/entrainment_case.hpp"

using namespace entrain::dem;
using namespace entrain::dem::experiment;

namespace {

constexpr double kD = 200e-6;

// One grain whose top stands half a diameter above H_bed = 0, at rest: the drag on it.
struct OneGrain {
  std::uint64_t id = 1;
  double r = 0.5 * kD, m = entrain::common::sphere_mass_kg(2650.0, kD);
  double x = 0.0, y = 0.0, z = 0.0, vx = 0.0, vy = 0.0, vz = 0.0, w = 0.0;
  std::uint8_t frozen = 0;
  double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
  ForceView view(double t) {
    ForceView v;
    v.n = 1;
    v.time_s = t;
    v.id = &id;
    v.radius = &r;
    v.mass = &m;
    v.x = &x, v.y = &y, v.z = &z;
    v.vx = &vx, v.vy = &vy, v.vz = &vz;
    v.wx = &w, v.wy = &w, v.wz = &w;
    v.frozen = &frozen;
    v.fx = &fx, v.fy = &fy, v.fz = &fz;
    v.tx = &tx, v.ty = &ty, v.tz = &tz;
    return v;
  }
};

double drag_x(AeroDrag& drag, double t) {
  OneGrain g;
  drag.add_forces(g.view(t));
  return g.fx;
}

AeroDrag drag_at(const fluid::WindProfile& w) {
  AeroDrag d(w, fluid::Air{}, fluid::AeroOptions{}, 2650.0, 10 * kD, 10 * kD);
  d.set_h_bed(0.0);
  return d;
}

std::string parse_error(const nlohmann::json& scene) {
  try {
    parse_experiment_scene(scene);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// u*(t) = u* min(1, t / ramp) after the wind's start; the drag at time t is that of the profile
// at u*(t), for the log law and for a table; a ramp of 0 is the step of today, at every time.
TEST(WindRamp, TheDragSeesUStarRisingLinearlyToItsValue) {
  const double u_star = 0.5, t0 = 1.0, ramp = 0.2;
  const auto law = fluid::WindProfile::log_law(u_star, kD / 30.0);
  AeroDrag ramped = drag_at(law);
  ramped.set_ramp(t0, ramp);
  EXPECT_EQ(ramped.speed_factor(t0 - 0.1), 0.0);
  EXPECT_EQ(ramped.speed_factor(t0), 0.0);
  EXPECT_DOUBLE_EQ(ramped.speed_factor(t0 + 0.05), 0.25);
  EXPECT_DOUBLE_EQ(ramped.speed_factor(t0 + 0.1), 0.5);
  EXPECT_DOUBLE_EQ(ramped.speed_factor(t0 + ramp), 1.0);
  EXPECT_EQ(ramped.speed_factor(t0 + 5.0), 1.0);
  for (double f : {0.25, 0.5, 0.9}) {
    AeroDrag at_f = drag_at(fluid::WindProfile::log_law(f * u_star, kD / 30.0));
    const double want = drag_x(at_f, 0.0);
    EXPECT_GT(want, 0.0);
    // (t0 + f ramp - t0) / ramp is f to a few ulp
    EXPECT_NEAR(drag_x(ramped, t0 + f * ramp), want, 1e-12 * want) << f;
  }
  AeroDrag full = drag_at(law);
  EXPECT_EQ(drag_x(ramped, t0 + 2 * ramp), drag_x(full, 0.0));
  EXPECT_EQ(drag_x(ramped, t0), 0.0);  // no wind yet
  // A table scales its speeds by the same factor.
  const auto table = fluid::WindProfile::table({0.0, 1e-4, 1e-3}, {0.0, 2.0, 4.0});
  AeroDrag tr = drag_at(table);
  tr.set_ramp(0.0, 0.1);
  AeroDrag half = drag_at(fluid::WindProfile::table({0.0, 1e-4, 1e-3}, {0.0, 1.0, 2.0}));
  EXPECT_DOUBLE_EQ(drag_x(tr, 0.05), drag_x(half, 0.0));
  // No ramp: the factor is 1 at every time, the force bit for bit the unramped one.
  AeroDrag step = drag_at(law);
  step.set_ramp(t0, 0.0);
  EXPECT_EQ(step.speed_factor(t0), 1.0);
  EXPECT_EQ(drag_x(step, t0), drag_x(full, t0));
}

// Two bonded grains, one above the other: pulled apart vertically the bond breaks in tension,
// slid past each other sideways it breaks in shear; the first one is recorded with its mode,
// its direction (lower to upper centre) and its upper grain's exposure above H_bed.
TEST(FirstBrokenBond, RecordsTheModeDirectionAndExposureOfTheFirstBondBroken) {
  for (const bool pull : {true, false}) {
    EngineConfig c;
    c.box.lo = {0.0, 0.0, 0.0};
    c.box.hi = {0.01, 0.01, 0.01};
    c.effects.gravity = false;
    c.effects.bonds = true;
    c.bond_strength_N = 1e-12;
    Engine e(c);
    GrainInit g;
    g.radius_m = 0.5 * kD;
    g.position_m = {0.005, 0.005, 0.005};
    g.velocity_m_s = pull ? Vec3{0.0, 0.0, -0.05} : Vec3{-0.05, 0.0, 0.0};
    e.add_grain(g);
    g.position_m.z += 0.99 * kD;
    g.velocity_m_s = pull ? Vec3{0.0, 0.0, 0.05} : Vec3{0.05, 0.0, 0.0};
    const std::uint64_t up = e.add_grain(g);
    ASSERT_EQ(e.form_bonds(), 1u);
    BedHeight hb(0.005, 0.4, 1e-4);
    BondTally tally(hb, kD);
    for (std::int64_t k = 0; k < 400 && !tally.first_broken().found; ++k) {
      e.step();
      tally.after_step(e, {k, e.time_s(), e.dt_s()});
    }
    const FirstBrokenBond& f = tally.first_broken();
    ASSERT_TRUE(f.found) << pull;
    EXPECT_EQ(f.mode, pull ? BondBreak::tension : BondBreak::shear);
    EXPECT_EQ(f.upper_grain_id, up);
    EXPECT_NEAR(norm(f.direction), 1.0, 1e-12);
    if (pull) {
      EXPECT_NEAR(f.from_vertical_deg, 0.0, 1e-6);
    } else {
      EXPECT_GT(f.from_vertical_deg, 0.0);  // slid: the upper grain moved downstream
      EXPECT_LT(f.from_vertical_deg, 45.0);
      EXPECT_NEAR(f.from_downstream_deg, 0.0, 1e-6);
    }
    EXPECT_GT(f.exposure_d, 1.0);
    EXPECT_LT(f.exposure_d, 2.0);
    EXPECT_NEAR(f.time_s, e.time_s(), 1e-15);
  }
}

// Each new field's parse error names its JSON pointer and its range.
TEST(ReadingOptions, ParseErrorsNameTheFieldAndRange) {
  using nlohmann::json;
  std::string m = parse_error({{"case", {{"wind", {{"ramp_s", 11.0}}}}}});
  EXPECT_NE(m.find("/case/wind/ramp_s"), std::string::npos) << m;
  EXPECT_NE(m.find("[0, 10]"), std::string::npos) << m;
  m = parse_error({{"case", {{"bed", {{"h_bed_porosity", 1.0}}}}}});
  EXPECT_NE(m.find("/case/bed/h_bed_porosity"), std::string::npos) << m;
  EXPECT_NE(m.find("[0, 1)"), std::string::npos) << m;
  m = parse_error({{"case", {{"bed", {{"h_bed_porosity", "seed"}}}}}});
  EXPECT_NE(m.find("/case/bed/h_bed_porosity"), std::string::npos) << m;
  EXPECT_NE(m.find("measured"), std::string::npos) << m;
  m = parse_error({{"case", {{"windows", {{"threshold_t_ref", -1.0}}}}}});
  EXPECT_NE(m.find("/case/windows/threshold_t_ref"), std::string::npos) << m;
  EXPECT_NE(m.find("[0, 100000]"), std::string::npos) << m;
  const ExperimentScene x = parse_experiment_scene(
      {{"case", {{"wind", {{"ramp_s", 0.05}}},
                 {"bed", {{"h_bed_porosity", 0.5}}},
                 {"windows", {{"threshold_t_ref", 22.0}}}}}});
  EXPECT_EQ(x.spec.wind_ramp_s, 0.05);
  EXPECT_EQ(x.spec.h_bed_porosity, 0.5);
  EXPECT_EQ(x.spec.threshold_window_t_ref, 22.0);
  const ExperimentScene y =
      parse_experiment_scene({{"case", {{"bed", {{"h_bed_porosity", "measured"}}}}}});
  EXPECT_LT(y.spec.h_bed_porosity, 0.0);
  // The validator names the spec's field.
  CaseSpec s;
  s.wind_ramp_s = -1.0;
  try {
    validate_case_spec(s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("case.wind.ramp_s"), std::string::npos);
  }
}
