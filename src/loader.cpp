// Scheme loader: parses a scheme document (docs/scheme-format.md) with nlohmann-json (private),
// validates every field and converts each accepted parameterization to the internal form.
// Fields are read with the shared helpers of common/json_fields.hpp; their FieldError becomes
// a Failure carrying the runtime's status code (include/entrain/status.def) and the pointer.
#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/constants.hpp"
#include "common/json_fields.hpp"
#include "src/form_names.hpp"
#include "src/scheme_internal.hpp"
#include "src/scheme_ranges.hpp"

namespace entrain::detail {
namespace {

using json = nlohmann::json;
using common::child_pointer;
using common::format_number;
using common::json_type_name;
using common::Range;
namespace ranges = scheme_ranges;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(entrain_status code, const std::string& pointer, const std::string& msg) {
  throw Failure{code, pointer, msg};
}

entrain_status status_of(common::FieldProblem problem) {
  switch (problem) {
    case common::FieldProblem::unknown_field: return ENTRAIN_ERR_UNKNOWN_FIELD;
    case common::FieldProblem::missing_field: return ENTRAIN_ERR_MISSING_FIELD;
    case common::FieldProblem::wrong_type: return ENTRAIN_ERR_WRONG_TYPE;
    case common::FieldProblem::not_finite: return ENTRAIN_ERR_NOT_FINITE;
    case common::FieldProblem::out_of_range: return ENTRAIN_ERR_OUT_OF_RANGE;
    case common::FieldProblem::unknown_value: return ENTRAIN_ERR_UNKNOWN_VALUE;
  }
  return ENTRAIN_ERR_INTERNAL;
}

// Runs a reader of common/json_fields.hpp. Its FieldError becomes a Failure: the status code of
// the problem, the pointer, and the message led by `what` (the field as the format names it).
template <class F>
decltype(auto) reading(const std::string& what, F&& f) {
  try {
    return f();
  } catch (const common::FieldError& e) {
    fail(status_of(e.problem()), e.where(), what.empty() ? e.message() : what + ": " + e.message());
  }
}

// Objects are checked here rather than by common::check_keys, which names the root "/": the
// pointer of the document itself is "".
void expect_object(const json& j, const std::string& ptr, const char* what) {
  if (!j.is_object())
    fail(ENTRAIN_ERR_WRONG_TYPE, ptr,
         std::string("expected ") + what + " (a JSON object), found " + json_type_name(j));
}

void check_keys(const json& j, const std::string& ptr, std::initializer_list<std::string_view> allowed) {
  reading("", [&] { common::check_keys(j, ptr, allowed); });
}

const json& need(const json& obj, const std::string& ptr, const char* key, const std::string& what) {
  return reading("", [&]() -> const json& { return common::required(obj, ptr, key, what); });
}

double number_at(const json& j, const std::string& ptr, const Range& r, const std::string& what) {
  return reading(what, [&] { return common::number_value(j, ptr, r); });
}

double number(const json& obj, const std::string& ptr, const char* key, const Range& r,
              const std::string& what) {
  return number_at(need(obj, ptr, key, what + " in " + r.str()), child_pointer(ptr, key), r, what);
}

std::string string_field(const json& obj, const std::string& ptr, const char* key,
                         const std::string& what) {
  const json& j = need(obj, ptr, key, what);
  return reading("", [&] { return common::string_value(j, child_pointer(ptr, key), what); });
}

// Index among `allowed` of the required string field `key`.
int choice(const json& obj, const std::string& ptr, const char* key,
           std::initializer_list<std::string_view> allowed) {
  std::string list;
  for (std::string_view a : allowed) ((list += list.empty() ? "\"" : ", \"") += a) += "\"";
  const json& j = need(obj, ptr, key, "one of " + list);
  return reading(key, [&] { return common::choice_value(j, child_pointer(ptr, key), allowed); });
}

// A fitted value: a number or {"value", "ci95": [lo, hi], "n"}; records what is known.
class Fits {
 public:
  Fits(Material& m, std::string base) : m_(m), base_(std::move(base)) {}

  double get(const json& obj, const std::string& ptr, const char* key, const Range& r,
             const std::string& what) {
    const std::string p = child_pointer(ptr, key);
    const json& j =
        need(obj, ptr, key, what + " in " + r.str() + " (a number or {\"value\", \"ci95\", \"n\"})");
    entrain_fit_info info{kNaN, kNaN, kNaN, 0};
    if (j.is_object()) {
      check_keys(j, p, {"value", "ci95", "n"});
      info.value = number(j, p, "value", r, what);
      auto ci = j.find("ci95");
      if (ci != j.end()) read_ci95(*ci, child_pointer(p, "ci95"), info);
      auto n = j.find("n");
      if (n != j.end()) info.n = sample_count(*n, child_pointer(p, "n"));
    } else {
      info.value = number_at(j, p, r, what);
    }
    m_.fits[p.substr(base_.size())] = info;
    return info.value;
  }

 private:
  // [lo, hi] around the value.
  static void read_ci95(const json& ci, const std::string& cp, entrain_fit_info& info) {
    if (!ci.is_array() || ci.size() != 2)
      fail(ENTRAIN_ERR_WRONG_TYPE, cp, "expected ci95 as an array of two numbers [lo, hi], found " +
                                           std::string(json_type_name(ci)));
    const Range any = Range{-kInf, kInf, false, false};
    info.ci95_lo = number_at(ci[0], cp + "/0", any, "the lower 95% bound");
    info.ci95_hi = number_at(ci[1], cp + "/1", any, "the upper 95% bound");
    if (!(info.ci95_lo <= info.value && info.value <= info.ci95_hi))
      fail(ENTRAIN_ERR_OUT_OF_RANGE, cp,
           "ci95 must satisfy lo <= value <= hi, found [" + format_number(info.ci95_lo) + ", " +
               format_number(info.ci95_hi) + "] around " + format_number(info.value));
  }

  // The sample count n, an integer >= 1 that fits int64_t.
  static int64_t sample_count(const json& n, const std::string& np) {
    if (!n.is_number_integer())
      fail(ENTRAIN_ERR_WRONG_TYPE, np, "expected the sample count n as an integer >= 1, found " +
                                           std::string(json_type_name(n)));
    const bool bad = n.is_number_unsigned()
                         ? (n.get<uint64_t>() == 0 || n.get<uint64_t>() > uint64_t(INT64_MAX))
                         : n.get<int64_t>() < 1;
    if (bad) fail(ENTRAIN_ERR_OUT_OF_RANGE, np, "the sample count n must be an integer >= 1");
    return n.get<int64_t>();
  }

  Material& m_;
  std::string base_;
};

bool valid_material_name(const std::string& s) {
  if (s.empty() || s.size() > 63) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  return true;
}

// The object `key` of the material at `ptr`, with its pointer.
struct Section {
  const json& o;
  std::string ptr;
};

Section section(const json& material, const std::string& ptr, const char* key, const std::string& need_what,
                const char* what) {
  const std::string p = child_pointer(ptr, key);
  const json& o = need(material, ptr, key, need_what);
  expect_object(o, p, what);
  return {o, p};
}

void parse_constants(const json& j, const std::string& ptr, entrain_material_params& p) {
  const Section s = section(j, ptr, "constants", "an object with the material's constants", "the constants");
  check_keys(s.o, s.ptr, {"particle_density_kg_m3", "air_density_kg_m3", "gravity_m_s2",
                          "air_kinematic_viscosity_m2_s"});
  p.constants.air_density_kg_m3 =
      number(s.o, s.ptr, "air_density_kg_m3", ranges::kAirDensity_kg_m3, "the air density (kg/m^3)");
  p.particle_density_kg_m3 = number(s.o, s.ptr, "particle_density_kg_m3", ranges::kParticleDensity_kg_m3,
                                    "the particle density (kg/m^3, above the air density)");
  if (!(p.particle_density_kg_m3 > p.constants.air_density_kg_m3))
    fail(ENTRAIN_ERR_OUT_OF_RANGE, child_pointer(s.ptr, "particle_density_kg_m3"),
         "the particle density (kg/m^3) must exceed the air density " +
             format_number(p.constants.air_density_kg_m3) + ", found " +
             format_number(p.particle_density_kg_m3));
  p.constants.gravity_m_s2 = number(s.o, s.ptr, "gravity_m_s2", ranges::kGravity_m_s2, "g (m/s^2)");
  p.constants.air_kinematic_viscosity_m2_s =
      number(s.o, s.ptr, "air_kinematic_viscosity_m2_s", ranges::kAirKinematicViscosity_m2_s,
             "the air kinematic viscosity (m^2/s)");
}

// A_N of Eq. 12 in the square-root form (the squared form's value and bounds converted).
void parse_A_N(const Section& t, Material& m, Fits& fits) {
  const std::string a = child_pointer(t.ptr, "A_N");
  const json& an = need(t.o, t.ptr, "A_N", "an object {\"form\", \"value\"}");
  expect_object(an, a, "A_N");
  check_keys(an, a, {"form", "value", "ci95", "n"});
  const int form = choice(an, a, "form", {"sqrt", "squared"});
  // The fitted value sits in the A_N object itself next to "form".
  json value_only = an;
  value_only.erase("form");
  json holder = json::object();
  holder["A_N"] = value_only;
  double v = fits.get(holder, t.ptr, "A_N", ranges::kA_N, "A_N");
  if (form == 1) {  // squared form stores A_N^2
    v = std::sqrt(v);
    entrain_fit_info& fi = m.fits["/threshold/A_N"];
    fi.value = v;
    fi.ci95_lo = std::sqrt(fi.ci95_lo);
    fi.ci95_hi = std::sqrt(fi.ci95_hi);
  }
  m.p.A_N_sqrt = v;
}

// The threshold table's nodes (threshold form 4, common/threshold_table.hpp): each {d_m,
// F_phi_over_weight, u_star_t_m_s}, in any order, no two at the same (d, F), and at one diameter
// no threshold below that of a weaker bond.
void parse_threshold_table(const Section& t, Material& m, Fits& fits) {
  const std::string count = "an array of 1 to " + std::to_string(ranges::kMaxThresholdTableNodes) + " nodes";
  const json& nodes = need(t.o, t.ptr, "nodes", count + " {d_m, F_phi_over_weight, u_star_t_m_s}");
  const std::string np = child_pointer(t.ptr, "nodes");
  if (!nodes.is_array() || nodes.empty() || nodes.size() > ranges::kMaxThresholdTableNodes)
    fail(nodes.is_array() ? ENTRAIN_ERR_OUT_OF_RANGE : ENTRAIN_ERR_WRONG_TYPE, np,
         "expected " + count + ", found " +
             (nodes.is_array() ? std::to_string(nodes.size()) + " nodes" : std::string(json_type_name(nodes))));
  std::vector<common::ThresholdNode> all;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string ip = np + "/" + std::to_string(i);
    expect_object(nodes[i], ip, "a threshold table node");
    check_keys(nodes[i], ip, {"d_m", "F_phi_over_weight", "u_star_t_m_s"});
    common::ThresholdNode n{};
    n.d_m = number(nodes[i], ip, "d_m", common::ranges::kDiameter_m, "the node's diameter (m)");
    n.F_phi_over_weight = number(nodes[i], ip, "F_phi_over_weight", ranges::kThresholdTableCohesion,
                                 "the node's bond strength F_phi / G");
    n.u_star_t_m_s = fits.get(nodes[i], ip, "u_star_t_m_s", ranges::kThresholdTableUStar_m_s,
                              "the node's threshold u*t (m/s)");
    all.push_back(n);
  }
  const entrain_constants& c = m.p.constants;
  common::ThresholdTableCheck check;
  m.threshold_table =
      common::threshold_table(all, m.p.particle_density_kg_m3, c.air_density_kg_m3, c.gravity_m_s2, &check);
  using Problem = common::ThresholdTableCheck::Problem;
  if (check.problem == Problem::duplicate)
    fail(ENTRAIN_ERR_OUT_OF_RANGE, np + "/" + std::to_string(check.node),
         "two nodes at the same diameter and F_phi_over_weight (this one and node " + std::to_string(check.other) + ")");
  if (check.problem == Problem::falling)
    fail(ENTRAIN_ERR_OUT_OF_RANGE, np + "/" + std::to_string(check.node),
         "u_star_t_m_s " + format_number(all[check.node].u_star_t_m_s) + " is below node " +
             std::to_string(check.other) + "'s " + format_number(all[check.other].u_star_t_m_s) +
             " at the same diameter and a weaker bond: a node's threshold must not fall as F_phi_over_weight grows");
}

// Version 1: Eq. 12 ("law": "shao_lu_2000"). Version 2: a named form, Eq. 12 itself
// ("jia-wang-eq12"), Eq. 12 with a fitted cohesion efficiency and exponent
// ("eq12-cohesion-power": u*t^2 = A_N^2 ((rho_p - rho_f)/rho_f) g d (1 + c_phi (F_phi/G)^n_phi)),
// its diameter powers, or a table of the threshold at a campaign's nodes ("threshold-table";
// A_N, c_phi, n_phi, p_d and p_d0 are then NaN). The constants are parsed before it.
void parse_threshold(const json& j, const std::string& ptr, int version, Material& m, Fits& fits) {
  const char* need_what = version == 1 ? "an object {\"law\", \"A_N\"}" : "an object {\"form\", ...}";
  const Section t = section(j, ptr, "threshold", need_what, "the threshold law");
  m.p.threshold_form = 0;
  m.p.threshold_c_phi = kNaN;
  m.p.threshold_n_phi = kNaN;
  m.p.threshold_p_d = 0.0;
  m.p.threshold_p_d0 = 0.0;
  if (version == 1) {
    check_keys(t.o, t.ptr, {"law", "A_N"});
    choice(t.o, t.ptr, "law", {"shao_lu_2000"});
  } else {
    m.p.threshold_form = choice(t.o, t.ptr, "form", form_names::kThreshold);
    // Each form adds fields to the one before it (docs/scheme-format.md, "threshold (version 2)").
    const int form = m.p.threshold_form;
    if (form == 4) {
      check_keys(t.o, t.ptr, {"form", "nodes"});
      parse_threshold_table(t, m, fits);
      m.p.A_N_sqrt = m.p.threshold_p_d = m.p.threshold_p_d0 = kNaN;
      return;
    }
    if (form == 0) check_keys(t.o, t.ptr, {"form", "A_N"});
    if (form == 1) check_keys(t.o, t.ptr, {"form", "A_N", "c_phi", "n_phi"});
    if (form == 2) check_keys(t.o, t.ptr, {"form", "A_N", "c_phi", "n_phi", "p_d"});
    if (form == 3) check_keys(t.o, t.ptr, {"form", "A_N", "c_phi", "n_phi", "p_d", "p_d0"});
    if (form == 3)
      m.p.threshold_p_d0 = fits.get(t.o, t.ptr, "p_d0", ranges::kThresholdDiameterExponent,
                                    "the cohesionless term's own diameter exponent p_d0 of (d / 1 mm)^(2 p_d0)");
    if (form >= 2)
      m.p.threshold_p_d =
          fits.get(t.o, t.ptr, "p_d", ranges::kThresholdDiameterExponent, "the diameter exponent p_d of (d / 1 mm)");
    if (form >= 1) {
      m.p.threshold_c_phi =
          fits.get(t.o, t.ptr, "c_phi", ranges::kCohesionEfficiency, "the cohesion efficiency c_phi");
      m.p.threshold_n_phi =
          fits.get(t.o, t.ptr, "n_phi", ranges::kCohesionExponent, "the cohesion exponent n_phi");
    }
  }
  parse_A_N(t, m, fits);
}

void parse_cohesion(const json& j, const std::string& ptr, entrain_material_params& p) {
  const Section c = section(j, ptr, "cohesion", "an object {\"rule\", ...}", "the cohesion rule");
  const int rule = choice(c.o, c.ptr, "rule", form_names::kCohesionRule);
  p.cohesion_rule = rule;
  if (rule == 0) {
    check_keys(c.o, c.ptr, {"rule", "default_F_phi_over_weight"});
    p.default_F_phi_over_weight =
        number(c.o, c.ptr, "default_F_phi_over_weight", ranges::kDefaultFphiOverWeight,
               "the default F_phi in units of the grain weight");
  } else {
    check_keys(c.o, c.ptr, {"rule", "gamma_N_m"});
    p.gamma_N_m = number(c.o, c.ptr, "gamma_N_m", ranges::kGamma_N_m, "gamma (N/m)");
  }
}

// The power table's nodes (rate form 3, common/rate_table.hpp): each {d_m, threshold_over_sqrt_gd,
// rate_at_threshold_per_m2_s, exponent}, in any order, no two at the same (d, T).
void parse_rate_table(const Section& r, Material& m, Fits& fits) {
  const json& nodes = need(r.o, r.ptr, "nodes", "an array of 1 to " + std::to_string(ranges::kMaxRateTableNodes) +
                                                    " nodes {d_m, threshold_over_sqrt_gd, rate_at_threshold_per_m2_s, exponent}");
  const std::string np = child_pointer(r.ptr, "nodes");
  if (!nodes.is_array() || nodes.empty() || nodes.size() > ranges::kMaxRateTableNodes)
    fail(nodes.is_array() ? ENTRAIN_ERR_OUT_OF_RANGE : ENTRAIN_ERR_WRONG_TYPE, np,
         "expected an array of 1 to " + std::to_string(ranges::kMaxRateTableNodes) + " nodes, found " +
             (nodes.is_array() ? std::to_string(nodes.size()) + " nodes" : std::string(json_type_name(nodes))));
  std::vector<common::RateNode> all;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string ip = np + "/" + std::to_string(i);
    expect_object(nodes[i], ip, "a rate table node");
    check_keys(nodes[i], ip, {"d_m", "threshold_over_sqrt_gd", "rate_at_threshold_per_m2_s", "exponent"});
    common::RateNode n{};
    n.d_m = number(nodes[i], ip, "d_m", common::ranges::kDiameter_m, "the node's diameter (m)");
    n.threshold_over_sqrt_gd = number(nodes[i], ip, "threshold_over_sqrt_gd", ranges::kRateTableThreshold,
                                      "the node's threshold u*t / sqrt(g d)");
    n.rate_at_threshold_per_m2_s = fits.get(nodes[i], ip, "rate_at_threshold_per_m2_s",
                                            ranges::kRateAtThreshold_per_m2_s,
                                            "the node's rate at the threshold (m^-2 s^-1)");
    n.exponent = fits.get(nodes[i], ip, "exponent", ranges::kRateTableExponent, "the node's power of u*/u*t");
    all.push_back(n);
  }
  std::size_t dup = 0;
  m.rate_table = common::rate_table(all, m.p.constants.gravity_m_s2, &dup);
  if (m.rate_table.diameters.empty())
    fail(ENTRAIN_ERR_OUT_OF_RANGE, np + "/" + std::to_string(dup),
         "two nodes at the same diameter and threshold (this one and an earlier one)");
}

// Version 1: Eq. 13 ("law": "shao_2008"). Version 2: a named form, Eq. 13 itself
// ("shao-2008-eq13"), Eq. 13 times (u*/u*t)^m ("eq13-ratio-power"), that times
// (u*t / sqrt(g d))^q ("eq13-threshold-power"), or a table of the rate at a campaign's nodes
// ("power-table"; xi, m and q are then NaN).
void parse_rate(const json& j, const std::string& ptr, int version, Material& m, Fits& fits) {
  entrain_material_params& p = m.p;
  const char* need_what = version == 1 ? "an object {\"law\", \"xi\"}" : "an object {\"form\", ...}";
  const Section r = section(j, ptr, "rate", need_what, "the rate law");
  p.rate_form = 0;
  p.rate_m = 0.0;
  p.rate_q = 0.0;
  if (version == 1) {
    check_keys(r.o, r.ptr, {"law", "xi"});
    choice(r.o, r.ptr, "law", {"shao_2008"});
  } else {
    p.rate_form = choice(r.o, r.ptr, "form", form_names::kRate);
    if (p.rate_form == 3) {
      check_keys(r.o, r.ptr, {"form", "nodes"});
      parse_rate_table(r, m, fits);
      p.xi = p.rate_m = p.rate_q = kNaN;
      return;
    }
    if (p.rate_form == 0) {
      check_keys(r.o, r.ptr, {"form", "xi"});
    } else if (p.rate_form == 1) {
      check_keys(r.o, r.ptr, {"form", "xi", "m"});
      p.rate_m = fits.get(r.o, r.ptr, "m", ranges::kRateRatioExponent, "the exponent m of (u*/u*t)");
    } else {
      check_keys(r.o, r.ptr, {"form", "xi", "m", "q"});
      p.rate_m = fits.get(r.o, r.ptr, "m", ranges::kRateRatioExponent, "the exponent m of (u*/u*t)");
      p.rate_q = fits.get(r.o, r.ptr, "q", ranges::kRateThresholdExponent, "the exponent q of (u*t / sqrt(g d))");
    }
  }
  p.xi = fits.get(r.o, r.ptr, "xi", ranges::kXi, "xi");
}

// The spread of the take-off speed, converted to the internal rules: 0 (lognormal median line
// a + b u* and sigma_ln), 1 or 2 (mean or median line with a constant std, converted per u*).
void parse_speed_spread(const json& o, const std::string& s, bool mean, entrain_material_params& p,
                        Fits& fits) {
  const Section sp = section(o, s, "spread", "an object {\"rule\", ...}", "the speed spread rule");
  const int rule =
      choice(sp.o, sp.ptr, "rule", {"constant_sigma_ln", "std_proportional_to_mean", "constant_std"});
  if (rule == 2) {
    check_keys(sp.o, sp.ptr, {"rule", "std_m_s"});
    p.speed_std_m_s = fits.get(sp.o, sp.ptr, "std_m_s", ranges::kSpeedStd_m_s, "the speed std (m/s)");
    p.speed_rule = mean ? 1 : 2;
    p.speed_sigma_ln = kNaN;
    p.speed_median_a_m_s = kNaN;
    p.speed_median_b = kNaN;
    return;
  }
  double sigma;
  double median_over_location;
  if (rule == 0) {
    check_keys(sp.o, sp.ptr, {"rule", "sigma_ln"});
    sigma = fits.get(sp.o, sp.ptr, "sigma_ln", ranges::kSigmaLn, "sigma_ln");
    median_over_location = mean ? std::exp(-0.5 * sigma * sigma) : 1.0;
  } else {
    check_keys(sp.o, sp.ptr, {"rule", "std_over_mean"});
    const double c = fits.get(sp.o, sp.ptr, "std_over_mean", ranges::kStdOverMean, "std/mean");
    sigma = std::sqrt(std::log1p(c * c));
    median_over_location = mean ? 1.0 / std::sqrt(1.0 + c * c) : 1.0;
  }
  p.speed_rule = 0;
  p.speed_sigma_ln = sigma;
  p.speed_median_a_m_s = p.speed_a_m_s * median_over_location;
  p.speed_median_b = p.speed_b * median_over_location;
}

// The Weibull take-off speed's spread (version 2): a constant shape k, so that std/mean is
// constant as with a constant sigma_ln. The location line is converted to the median,
// median = mean (ln 2)^(1/k) / Gamma(1 + 1/k).
void parse_weibull_speed_spread(const json& o, const std::string& s, bool mean,
                                entrain_material_params& p, Fits& fits) {
  const Section sp = section(o, s, "spread", "an object {\"rule\": \"constant_shape\", \"shape_k\"}",
                             "the speed spread rule");
  choice(sp.o, sp.ptr, "rule", {"constant_shape"});
  check_keys(sp.o, sp.ptr, {"rule", "shape_k"});
  const double k = fits.get(sp.o, sp.ptr, "shape_k", ranges::kWeibullShape, "the Weibull shape k");
  const double median_over_location = mean ? std::pow(std::log(2.0), 1.0 / k) / std::tgamma(1.0 + 1.0 / k) : 1.0;
  p.speed_rule = 0;
  p.speed_sigma_ln = kNaN;
  p.speed_weibull_k = k;
  p.speed_median_a_m_s = p.speed_a_m_s * median_over_location;
  p.speed_median_b = p.speed_b * median_over_location;
}

// Eq. 14: the take-off speed, its location a + b u* and its spread; lognormal, or (version 2)
// Weibull.
void parse_takeoff_speed(const json& j, const std::string& ptr, int version, entrain_material_params& p,
                         Fits& fits) {
  const Section s = section(j, ptr, "takeoff_speed", "an object {\"distribution\", \"location\", \"spread\"}",
                            "the take-off speed law");
  check_keys(s.o, s.ptr, {"distribution", "location", "spread"});
  p.speed_shape = version == 1 ? choice(s.o, s.ptr, "distribution", {"lognormal"})
                               : choice(s.o, s.ptr, "distribution", form_names::kLaunchShape);
  p.speed_weibull_k = kNaN;
  const Section l = section(s.o, s.ptr, "location", "an object {\"statistic\", \"a_m_s\", \"b\"}",
                            "the speed location law");
  check_keys(l.o, l.ptr, {"statistic", "a_m_s", "b"});
  const bool mean = choice(l.o, l.ptr, "statistic", {"median", "mean"}) == 1;
  const double a = fits.get(l.o, l.ptr, "a_m_s", ranges::kSpeedLine, "the intercept a (m/s)");
  const double b = fits.get(l.o, l.ptr, "b", ranges::kSpeedLine, "the slope b");
  p.speed_a_m_s = a;
  p.speed_b = b;
  if (p.speed_shape == 0)
    parse_speed_spread(s.o, s.ptr, mean, p, fits);
  else
    parse_weibull_speed_spread(s.o, s.ptr, mean, p, fits);
  if (a <= 0.0 && b <= 0.0)
    fail(ENTRAIN_ERR_OUT_OF_RANGE, l.ptr,
         "the speed location a + b u* must be positive for some u* >= 0; found a = " + format_number(a) +
             ", b = " + format_number(b));
}

// Eq. 14: the take-off angle alpha. Lognormal, as median and sigma_ln or as mean and std; or
// (version 2) Weibull, as scale and shape: alpha = scale (-ln U)^(1/k).
void parse_takeoff_angle(const json& j, const std::string& ptr, int version, entrain_material_params& p,
                         Fits& fits) {
  const Section s = section(j, ptr, "takeoff_angle_alpha",
                            "an object {\"distribution\", \"parameterization\", ...}", "the alpha law");
  p.alpha_shape = version == 1 ? choice(s.o, s.ptr, "distribution", {"lognormal"})
                               : choice(s.o, s.ptr, "distribution", form_names::kLaunchShape);
  p.alpha_weibull_scale_rad = kNaN;
  p.alpha_weibull_k = kNaN;
  if (p.alpha_shape == 1) {
    choice(s.o, s.ptr, "parameterization", {"scale_shape"});
    check_keys(s.o, s.ptr, {"distribution", "parameterization", "scale_deg", "shape_k"});
    p.alpha_weibull_scale_rad = common::kRadPerDegree *
                                fits.get(s.o, s.ptr, "scale_deg", ranges::kAlpha_deg, "the alpha scale (deg)");
    p.alpha_weibull_k = fits.get(s.o, s.ptr, "shape_k", ranges::kWeibullShape, "the alpha Weibull shape k");
    p.alpha_median_rad = kNaN;
    p.alpha_sigma_ln = kNaN;
    return;
  }
  const int par = choice(s.o, s.ptr, "parameterization", {"median_sigma_ln", "mean_std"});
  if (par == 0) {
    check_keys(s.o, s.ptr, {"distribution", "parameterization", "median_deg", "sigma_ln"});
    p.alpha_median_rad = common::kRadPerDegree *
                         fits.get(s.o, s.ptr, "median_deg", ranges::kAlpha_deg, "the alpha median (deg)");
    p.alpha_sigma_ln = fits.get(s.o, s.ptr, "sigma_ln", ranges::kSigmaLn, "the alpha sigma_ln");
  } else {
    check_keys(s.o, s.ptr, {"distribution", "parameterization", "mean_deg", "std_deg"});
    const double m = fits.get(s.o, s.ptr, "mean_deg", ranges::kAlpha_deg, "the alpha mean (deg)");
    const double sd = fits.get(s.o, s.ptr, "std_deg", ranges::kAngleStd_deg, "the alpha std (deg)");
    const double c = sd / m;
    p.alpha_sigma_ln = std::sqrt(std::log1p(c * c));
    p.alpha_median_rad = common::kRadPerDegree * m / std::sqrt(1.0 + c * c);
  }
}

// Eq. 15: the normal lateral angle beta.
void parse_lateral_angle(const json& j, const std::string& ptr, entrain_material_params& p, Fits& fits) {
  const Section s = section(j, ptr, "lateral_angle_beta",
                            "an object {\"distribution\", \"mean_deg\", \"std_deg\"}", "the beta law");
  check_keys(s.o, s.ptr, {"distribution", "mean_deg", "std_deg"});
  choice(s.o, s.ptr, "distribution", {"normal"});
  p.beta_mean_rad =
      common::kRadPerDegree * fits.get(s.o, s.ptr, "mean_deg", ranges::kBetaMean_deg, "the beta mean (deg)");
  p.beta_std_rad =
      common::kRadPerDegree * fits.get(s.o, s.ptr, "std_deg", ranges::kAngleStd_deg, "the beta std (deg)");
}

// The launch reference height above the bed surface (grain diameters): version 2's optional
// field; the seed's take-off criterion (grain centre 1 d above H_bed) where absent.
double launch_reference_height_d(const json& j, const std::string& ptr, int version) {
  if (version == 1 || !j.contains("launch_reference_height_d")) return 1.0;
  return number(j, ptr, "launch_reference_height_d", ranges::kLaunchReferenceHeight_d,
                "the launch reference height above the bed surface (grain diameters)");
}

// One axis of the calibrated domain, the object `key` {"min", "max"} (and, with levels, the
// optional "levels": the measured values, ascending, inside [min, max]); max >= min.
DomainAxis parse_domain_axis(const json& o, const std::string& ptr, const char* key, const Range& r, bool with_levels,
                             const std::string& what) {
  const Section s = section(o, ptr, key, std::string("an object {\"min\", \"max\"") + (with_levels ? ", \"levels\"}" : "}"),
                            what.c_str());
  if (with_levels)
    check_keys(s.o, s.ptr, {"min", "max", "levels"});
  else
    check_keys(s.o, s.ptr, {"min", "max"});
  DomainAxis a;
  a.stated = true;
  a.lo = number(s.o, s.ptr, "min", r, what + ", its smallest");
  a.hi = number(s.o, s.ptr, "max", Range{a.lo, r.hi, true, r.hi_closed}, what + ", its largest (at least min)");
  if (!with_levels || !s.o.contains("levels")) return a;
  const std::string lp = child_pointer(s.ptr, "levels");
  const json& levels = s.o["levels"];
  if (!levels.is_array() || levels.empty() || levels.size() > ranges::kMaxDomainLevels)
    fail(levels.is_array() ? ENTRAIN_ERR_OUT_OF_RANGE : ENTRAIN_ERR_WRONG_TYPE, lp,
         what + ": expected the measured levels as an array of 1 to " + std::to_string(ranges::kMaxDomainLevels) +
             " numbers, found " +
             (levels.is_array() ? std::to_string(levels.size()) + " values" : std::string(json_type_name(levels))));
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const Range in = i == 0 ? Range::closed(a.lo, a.hi) : Range{a.levels.back(), a.hi, false, true};
    a.levels.push_back(number_at(levels[i], lp + "/" + std::to_string(i), in,
                                 what + ", a measured level (ascending, inside [min, max])"));
  }
  return a;
}

// The calibrated domain (version 2's optional "domain"): the campaign's diameters and cohesions,
// and, where the file states them, the u* / u*t and u* of its rate runs. Absent (and in every
// version 1 file): domain unknown.
Domain parse_domain(const json& j, const std::string& ptr, int version) {
  Domain d;
  if (version == 1 || !j.contains("domain")) return d;
  const Section s = section(j, ptr, "domain", "an object {\"diameter_m\", \"F_phi_over_weight\", ...}",
                            "the calibrated domain");
  check_keys(s.o, s.ptr, {"source", "diameter_m", "F_phi_over_weight", "u_star_over_threshold", "u_star_m_s"});
  if (s.o.contains("source")) string_field(s.o, s.ptr, "source", "where the domain comes from (a string)");
  d.known = true;
  d.diameter_m = parse_domain_axis(s.o, s.ptr, "diameter_m", ranges::kDomainDiameter_m, true,
                                   "the calibrated diameters (m)");
  d.F_phi_over_weight = parse_domain_axis(s.o, s.ptr, "F_phi_over_weight", ranges::kDomainCohesion, true,
                                          "the calibrated cohesions F_phi/G");
  if (s.o.contains("u_star_over_threshold"))
    d.u_star_over_threshold = parse_domain_axis(s.o, s.ptr, "u_star_over_threshold", ranges::kDomainUStarOverThreshold,
                                                false, "the rate runs' u*/u*t");
  if (s.o.contains("u_star_m_s"))
    d.u_star_m_s = parse_domain_axis(s.o, s.ptr, "u_star_m_s", ranges::kDomainUStar_m_s, false, "the rate runs' u* (m/s)");
  return d;
}

Material parse_material(const std::string& name, const json& j, const std::string& ptr, int version) {
  Material m;
  m.name = name;
  Fits fits(m, ptr);
  expect_object(j, ptr, "a material");
  if (version == 1)
    check_keys(j, ptr, {"constants", "threshold", "cohesion", "rate", "takeoff_speed",
                        "takeoff_angle_alpha", "lateral_angle_beta"});
  else
    check_keys(j, ptr, {"constants", "threshold", "cohesion", "rate", "takeoff_speed",
                        "takeoff_angle_alpha", "lateral_angle_beta", "launch_reference_height_d", "domain"});
  parse_constants(j, ptr, m.p);
  parse_threshold(j, ptr, version, m, fits);
  parse_cohesion(j, ptr, m.p);
  parse_rate(j, ptr, version, m, fits);
  parse_takeoff_speed(j, ptr, version, m.p, fits);
  parse_takeoff_angle(j, ptr, version, m.p, fits);
  parse_lateral_angle(j, ptr, m.p, fits);
  m.p.launch_reference_height_d = launch_reference_height_d(j, ptr, version);
  m.domain = parse_domain(j, ptr, version);
  return m;
}

void line_column(const char* data, size_t size, size_t byte, int& line, int& column) {
  // nlohmann reports the 1-based position of the last character read.
  line = 1;
  column = 1;
  const size_t end = byte == 0 ? 0 : (byte - 1 < size ? byte - 1 : size);
  for (size_t i = 0; i < end; ++i) {
    if (data[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
}

}  // namespace

// Follows the parser through the document so that a number the lexer cannot hold (1e999, an
// infinity) is reported with the JSON pointer of the value being parsed.
class PathTracker {
 public:
  bool operator()(int, json::parse_event_t ev, json& parsed) {
    switch (ev) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        frames_.push_back({ev == json::parse_event_t::array_start, name_of_next(), "", 0});
        break;
      case json::parse_event_t::key:
        if (!frames_.empty()) frames_.back().key = parsed.is_string() ? parsed.get<std::string>() : "";
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
        break;
      case json::parse_event_t::value:
        if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
        break;
    }
    return true;
  }
  // Pointer of the value the parser is reading now.
  std::string current() const { return path() + name_of_next(); }

 private:
  struct Frame {
    bool array;
    std::string name;  // "/token" of this container in its parent
    std::string key;   // last key read (objects)
    size_t count;      // elements completed (arrays)
  };
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) p += f.name;
    return p;
  }
  std::string name_of_next() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    return f.array ? "/" + std::to_string(f.count) : child_pointer("", f.key);
  }
  std::vector<Frame> frames_;
};

namespace {

// The document as JSON; a syntax error or a number beyond the double range is a Failure.
json parse_json(const char* data, size_t size) {
  PathTracker tracker;
  try {
    return json::parse(data, data + size, std::ref(tracker));
  } catch (const json::out_of_range&) {
    // The lexer refuses numbers beyond the double range (406): an infinity in the file.
    throw Failure{ENTRAIN_ERR_NOT_FINITE, tracker.current(),
                  "a number overflows the double range (infinite); expected a finite number"};
  } catch (const json::parse_error& e) {
    Failure f{ENTRAIN_ERR_SYNTAX, "", ""};
    line_column(data, size, e.byte, f.line, f.column);
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: ..."
    std::string what = e.what();
    auto colon = what.find(": ");
    f.message = "JSON syntax error at line " + std::to_string(f.line) + ", column " +
                std::to_string(f.column) + ": " +
                (colon == std::string::npos ? what : what.substr(colon + 2));
    throw f;
  }
}

// The format version (ENTRAIN_SCHEME_FORMAT_VERSION_MIN..MAX).
int check_format_and_version(const json& doc) {
  const std::string format = string_field(doc, "", "format", "\"" ENTRAIN_SCHEME_FORMAT_NAME "\"");
  if (format != ENTRAIN_SCHEME_FORMAT_NAME)
    fail(ENTRAIN_ERR_UNKNOWN_FORMAT, "/format",
         "format '" + format + "' is not \"" ENTRAIN_SCHEME_FORMAT_NAME "\"");
  const json& v = need(doc, "", "version", "an integer version");
  if (!v.is_number_integer())
    fail(ENTRAIN_ERR_WRONG_TYPE, "/version",
         std::string("expected the format version as an integer, found ") + json_type_name(v));
  const bool neg = !v.is_number_unsigned() && v.get<int64_t>() < 0;
  if (neg || v.get<uint64_t>() < ENTRAIN_SCHEME_FORMAT_VERSION_MIN ||
      v.get<uint64_t>() > ENTRAIN_SCHEME_FORMAT_VERSION_MAX)
    fail(ENTRAIN_ERR_UNKNOWN_VERSION, "/version",
         "format version " + v.dump() + " is not supported; this library reads versions " +
             std::to_string(ENTRAIN_SCHEME_FORMAT_VERSION_MIN) + " to " +
             std::to_string(ENTRAIN_SCHEME_FORMAT_VERSION_MAX));
  return int(v.get<int64_t>());
}

// `j` at `ptr` must be an array (ENTRAIN_ERR_WRONG_TYPE otherwise); check(element, pointer)
// is called on each element in turn.
template <class Check>
void each_element(const json& j, const std::string& ptr, const char* expected, Check&& check) {
  if (!j.is_array())
    fail(ENTRAIN_ERR_WRONG_TYPE, ptr, std::string("expected ") + expected + ", found " + json_type_name(j));
  for (size_t i = 0; i < j.size(); ++i) check(j[i], ptr + "/" + std::to_string(i));
}

// name, and the optional description and notes.
void parse_header(const json& doc, Scheme& s) {
  s.name = string_field(doc, "", "name", "the scheme's name, a non-empty string");
  if (s.name.empty()) fail(ENTRAIN_ERR_OUT_OF_RANGE, "/name", "the scheme's name must not be empty");
  if (doc.contains("description") && !doc["description"].is_string())
    fail(ENTRAIN_ERR_WRONG_TYPE, "/description",
         std::string("expected a string, found ") + json_type_name(doc["description"]));
  if (doc.contains("notes"))
    each_element(doc["notes"], "/notes", "an array of strings", [](const json& e, const std::string& ep) {
      if (!e.is_string())
        fail(ENTRAIN_ERR_WRONG_TYPE, ep, std::string("expected a string, found ") + json_type_name(e));
    });
}

void parse_provenance(const json& doc, Scheme& s) {
  const std::string p = "/provenance";
  const json& pv = need(doc, "", "provenance", "an object {\"producer\", \"date\", \"settings\", \"seeds\"}");
  expect_object(pv, p, "the provenance");
  check_keys(pv, p, {"producer", "date", "settings", "seeds"});
  s.producer = string_field(pv, p, "producer", "what produced the file (a string)");
  const std::string date = string_field(pv, p, "date", "an ISO 8601 date (a string)");
  if (date.size() < 10 || date[4] != '-' || date[7] != '-')
    fail(ENTRAIN_ERR_OUT_OF_RANGE, "/provenance/date",
         "expected an ISO 8601 date YYYY-MM-DD[Thh:mm:ssZ], found '" + date + "'");
  if (pv.contains("settings") && !pv["settings"].is_object())
    fail(ENTRAIN_ERR_WRONG_TYPE, "/provenance/settings",
         std::string("expected an object, found ") + json_type_name(pv["settings"]));
  if (pv.contains("seeds"))
    each_element(pv["seeds"], "/provenance/seeds", "an array of non-negative integers",
                 [](const json& e, const std::string& ep) {
                   if (!e.is_number_unsigned())
                     fail(e.is_number_integer() ? ENTRAIN_ERR_OUT_OF_RANGE : ENTRAIN_ERR_WRONG_TYPE, ep,
                          std::string("expected a non-negative integer seed, found ") + e.dump());
                 });
}

void parse_materials(const json& doc, int version, Scheme& s) {
  const json& mats = need(doc, "", "materials", "an object with one entry per material");
  expect_object(mats, "/materials", "the materials");
  if (mats.empty()) fail(ENTRAIN_ERR_OUT_OF_RANGE, "/materials", "expected at least one material");
  for (auto it = mats.begin(); it != mats.end(); ++it) {
    const std::string ptr = child_pointer("/materials", it.key());
    if (!valid_material_name(it.key()))
      fail(ENTRAIN_ERR_OUT_OF_RANGE, ptr,
           "material name '" + it.key() + "' must be 1-63 characters of [a-z0-9_-]");
    s.materials.push_back(parse_material(it.key(), it.value(), ptr, version));
  }
}

}  // namespace

Scheme parse_scheme(const char* data, size_t size) {
  const json doc = parse_json(data, size);
  expect_object(doc, "", "a scheme document");
  check_keys(doc, "", {"format", "version", "name", "description", "provenance", "notes", "materials"});
  const int version = check_format_and_version(doc);
  Scheme s;
  s.version = version;
  parse_header(doc, s);
  parse_provenance(doc, s);
  parse_materials(doc, version, s);
  return s;
}

void fill_error(entrain_error* err, const Failure& f) {
  if (!err) return;
  err->code = f.code;
  err->line = f.line;
  err->column = f.column;
  std::snprintf(err->json_pointer, sizeof err->json_pointer, "%s", f.pointer.c_str());
  std::snprintf(err->message, sizeof err->message, "%s", f.message.c_str());
}

}  // namespace entrain::detail
