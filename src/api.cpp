// The C API (include/entrain/entrain.h): argument checks, error reporting, dispatch. No call
// lets an exception, an abort or a print escape to the caller.
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <iterator>
#include <new>
#include <string>
#include <string_view>
#include <system_error>

#include "entrain/entrain.h"
#include "src/domain.hpp"
#include "src/form_names.hpp"
#include "src/physics.hpp"
#include "src/sampler.hpp"
#include "src/scheme_internal.hpp"
#include "src/scheme_ranges.hpp"

using entrain::detail::Failure;

namespace {

entrain_status report(entrain_error* err, entrain_status code, const std::string& msg,
                      const std::string& pointer = "") {
  entrain::detail::fill_error(err, Failure{code, pointer, msg});
  return code;
}

entrain_status ok(entrain_error* err) {
  if (err) {
    err->code = ENTRAIN_OK;
    err->line = err->column = 0;
    err->json_pointer[0] = '\0';
    err->message[0] = '\0';
  }
  return ENTRAIN_OK;
}

// Runs f, turning library exceptions into status codes.
template <class F>
entrain_status guarded(entrain_error* err, F&& f) {
  try {
    return f();
  } catch (const Failure& fl) {
    entrain::detail::fill_error(err, fl);
    return fl.code;
  } catch (const std::bad_alloc&) {
    return report(err, ENTRAIN_ERR_OUT_OF_MEMORY, "memory allocation failed");
  } catch (const std::exception& e) {
    return report(err, ENTRAIN_ERR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return report(err, ENTRAIN_ERR_INTERNAL, "internal error");
  }
}

entrain_status check_material(const entrain_scheme* s, int material, entrain_error* err) {
  if (!s) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "scheme is NULL");
  const int n = int(s->s.materials.size());
  if (material < 0 || material >= n)
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "material index " + std::to_string(material) + " is outside [0, " +
                      std::to_string(n - 1) + "]");
  return ENTRAIN_OK;
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

// A host's constants obey the rules of a scheme file's (src/scheme_ranges.hpp).
entrain_status check_constants(const entrain_constants* c, entrain_error* err) {
  namespace ranges = entrain::detail::scheme_ranges;
  if (!c) return ENTRAIN_OK;
  auto bad = [&](const char* field, const entrain::common::Range& r, const char* unit) {
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  std::string("constants.") + field + " must be in " + r.str() + " " + unit);
  };
  if (!ranges::kGravity_m_s2.contains(c->gravity_m_s2))
    return bad("gravity_m_s2", ranges::kGravity_m_s2, "m/s^2");
  if (!ranges::kAirDensity_kg_m3.contains(c->air_density_kg_m3))
    return bad("air_density_kg_m3", ranges::kAirDensity_kg_m3, "kg/m^3");
  if (!ranges::kAirKinematicViscosity_m2_s.contains(c->air_kinematic_viscosity_m2_s))
    return bad("air_kinematic_viscosity_m2_s", ranges::kAirKinematicViscosity_m2_s, "m^2/s");
  return ENTRAIN_OK;
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The bytes of a scheme file; a Failure with ENTRAIN_ERR_IO naming the path and the reason when
// it cannot be opened or read. A directory is refused before it is opened: on POSIX systems
// the open succeeds and only the read fails.
std::string read_file(const char* path) {
  auto io_failure = [&](const char* what, const std::string& reason) {
    return Failure{ENTRAIN_ERR_IO, "", std::string("cannot ") + what + " scheme file '" + path + "': " + reason};
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw io_failure("read", "is a directory");
  std::FILE* f = std::fopen(path, "rb");
  if (!f) throw io_failure("open", std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  const int error = errno;
  std::fclose(f);
  if (failed) throw io_failure("read", std::strerror(error));
  return text;
}

entrain_status load(const char* data, size_t size, entrain_scheme** out, entrain_error* err) {
  return guarded(err, [&]() -> entrain_status {
    auto* h = new entrain_scheme{entrain::detail::parse_scheme(data, size)};
    *out = h;
    return ok(err);
  });
}

// A per-call domain policy: one of entrain_domain_policy, ENTRAIN_DOMAIN_SCHEME included.
entrain_status check_call_policy(const char* name, int policy, entrain_error* err) {
  if (policy >= ENTRAIN_DOMAIN_SCHEME && policy <= ENTRAIN_DOMAIN_REFUSE) return ENTRAIN_OK;
  return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                std::string(name) + " " + std::to_string(policy) +
                    " is not one of ENTRAIN_DOMAIN_SCHEME (0, the handle's), ENTRAIN_DOMAIN_EXTRAPOLATE (1), "
                    "ENTRAIN_DOMAIN_CLAMP (2), ENTRAIN_DOMAIN_REFUSE (3)");
}

// The policy a call runs under: its own, or the handle's for ENTRAIN_DOMAIN_SCHEME.
int call_policy(const entrain_scheme* s, int policy) {
  return policy == ENTRAIN_DOMAIN_SCHEME ? s->domain_policy.load(std::memory_order_relaxed) : policy;
}

// ENTRAIN_ERR_OUTSIDE_DOMAIN for a refused point, naming the field, the domain and its pointer.
entrain_status refuse(entrain_error* err, const entrain::detail::Material& m, const entrain::detail::Placement& pl,
                      int policy) {
  return report(err, ENTRAIN_ERR_OUTSIDE_DOMAIN, entrain::detail::describe(pl, m.domain, m.name, policy),
                entrain::detail::domain_pointer(pl, m.name));
}

// What a batch's message says of its elements outside the domain; "" when there were none.
std::string outside_words(const entrain::detail::DomainTally& t, const entrain::detail::Material& m, int policy,
                          const char* what) {
  if (!t.first.outside()) return "";
  std::string s = "; " + std::to_string(t.clamped + t.refused) + " " + what + " outside the calibrated domain (";
  if (t.clamped) s += std::to_string(t.clamped) + " clamped to it";
  if (t.clamped && t.refused) s += ", ";
  if (t.refused) s += std::to_string(t.refused) + " refused: NaN";
  return s + "), the first: " + entrain::detail::describe(t.first, m.domain, m.name, policy);
}

entrain_status resolve_options(const entrain_options* o, entrain_options& r, entrain_error* err) {
  entrain_options_init(&r);
  if (o) r = *o;
  if (r.launch_model < ENTRAIN_LAUNCH_SCHEME || r.launch_model > ENTRAIN_LAUNCH_SPEED_3P3_USTAR)
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "options.launch_model " + std::to_string(r.launch_model) +
                      " is not one of ENTRAIN_LAUNCH_SCHEME (0), ENTRAIN_LAUNCH_ANDERSON_HAFF (1), "
                      "ENTRAIN_LAUNCH_SPEED_3P3_USTAR (2)");
  if (r.transform != ENTRAIN_TRANSFORM_EXACT && r.transform != ENTRAIN_TRANSFORM_FAST)
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "options.transform " + std::to_string(r.transform) +
                      " is not ENTRAIN_TRANSFORM_EXACT (0) or ENTRAIN_TRANSFORM_FAST (1)");
  if (r.check_inputs != 0 && r.check_inputs != 1)
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "options.check_inputs must be 0 or 1");
  if (entrain_status st = check_call_policy("options.domain_policy", r.domain_policy, err)) return st;
  if (!(std::isfinite(r.super_particle_weight) && r.super_particle_weight >= 1.0))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "options.super_particle_weight must be finite and >= 1, found " +
                      fmt(r.super_particle_weight));
  return check_constants(r.constants, err);
}

entrain_status check_batch(const entrain_batch* b, entrain_error* err) {
  if (!b) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "batch is NULL");
  if (b->n1 != 0 && b->n0 > SIZE_MAX / b->n1)
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "batch n0 * n1 overflows size_t");
  return ENTRAIN_OK;
}

entrain_status need_view(const void* data, const char* name, entrain_error* err) {
  if (!data) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, std::string(name) + ".data is NULL");
  return ENTRAIN_OK;
}

}  // namespace

extern "C" {

const char* entrain_version_string(void) { return ENTRAIN_VERSION_STRING; }
int entrain_version_number(void) { return ENTRAIN_VERSION_NUMBER; }

entrain_status entrain_scheme_load_buffer(const char* data, size_t size, entrain_scheme** out,
                                          entrain_error* err) {
  if (!out) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!data && size) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "data is NULL");
  return load(data ? data : "", size, out, err);
}

entrain_status entrain_scheme_load_file(const char* path, entrain_scheme** out, entrain_error* err) {
  if (!out) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!path) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "path is NULL");
  return guarded(err, [&]() -> entrain_status {
    const std::string text = read_file(path);
    return load(text.data(), text.size(), out, err);
  });
}

entrain_status entrain_scheme_load_default(entrain_scheme** out, entrain_error* err) {
  size_t n = 0;
  const char* text = entrain_default_scheme_text(&n);
  return entrain_scheme_load_buffer(text, n, out, err);
}

void entrain_scheme_free(entrain_scheme* scheme) { delete scheme; }

const char* entrain_scheme_name(const entrain_scheme* s) { return s ? s->s.name.c_str() : nullptr; }
const char* entrain_scheme_producer(const entrain_scheme* s) {
  return s ? s->s.producer.c_str() : nullptr;
}
int entrain_scheme_material_count(const entrain_scheme* s) {
  return s ? int(s->s.materials.size()) : 0;
}
const char* entrain_scheme_material_name(const entrain_scheme* s, int material) {
  if (!s || material < 0 || material >= int(s->s.materials.size())) return nullptr;
  return s->s.materials[size_t(material)].name.c_str();
}

entrain_status entrain_scheme_material_index(const entrain_scheme* s, const char* name,
                                             int* material, entrain_error* err) {
  if (!s || !name || !material)
    return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "scheme, name and material must not be NULL");
  std::string list;
  for (size_t i = 0; i < s->s.materials.size(); ++i) {
    if (s->s.materials[i].name == name) {
      *material = int(i);
      return ok(err);
    }
    list += (i ? ", " : "") + s->s.materials[i].name;
  }
  *material = -1;
  return report(err, ENTRAIN_ERR_UNKNOWN_MATERIAL,
                std::string("the scheme has no material '") + name + "'; it has: " + list,
                std::string("/materials/") + name);
}

entrain_status entrain_scheme_material_params(const entrain_scheme* s, int material,
                                              entrain_material_params* out, entrain_error* err) {
  if (entrain_status st = check_material(s, material, err)) return st;
  if (!out) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "out is NULL");
  *out = s->s.materials[size_t(material)].p;
  return ok(err);
}

int entrain_scheme_format_version(const entrain_scheme* s) { return s ? s->s.version : 0; }

entrain_status entrain_scheme_material_form(const entrain_scheme* s, int material, const char* part,
                                            const char** name, entrain_error* err) {
  namespace names = entrain::detail::form_names;
  if (entrain_status st = check_material(s, material, err)) return st;
  if (!part || !name) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "part and name must not be NULL");
  const entrain_material_params& p = s->s.materials[size_t(material)].p;
  const struct {
    const char* part;
    std::initializer_list<std::string_view> known;
    int code;
  } parts[] = {{"threshold", names::kThreshold, p.threshold_form},
               {"rate", names::kRate, p.rate_form},
               {"cohesion", names::kCohesionRule, p.cohesion_rule},
               {"takeoff_speed", names::kLaunchShape, p.speed_shape},
               {"takeoff_angle_alpha", names::kLaunchShape, p.alpha_shape}};
  std::string list;
  for (const auto& e : parts) {
    if (std::strcmp(part, e.part) == 0) {
      // The names are literals: their views end in a NUL.
      *name = e.known.begin()[e.code].data();
      return ok(err);
    }
    list += std::string(list.empty() ? "" : ", ") + e.part;
  }
  return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                std::string("part '") + part + "' is not one of " + list);
}

int entrain_scheme_fit_count(const entrain_scheme* s, int material) {
  if (!s || material < 0 || material >= int(s->s.materials.size())) return 0;
  return int(s->s.materials[size_t(material)].fits.size());
}

const char* entrain_scheme_fit_field(const entrain_scheme* s, int material, int index) {
  if (index < 0 || index >= entrain_scheme_fit_count(s, material)) return nullptr;
  const auto& fits = s->s.materials[size_t(material)].fits;
  return std::next(fits.begin(), index)->first.c_str();
}

entrain_status entrain_scheme_fit_info(const entrain_scheme* s, int material, const char* field,
                                       entrain_fit_info* out, entrain_error* err) {
  if (entrain_status st = check_material(s, material, err)) return st;
  if (!field || !out) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "field and out must not be NULL");
  const auto& m = s->s.materials[size_t(material)];
  auto it = m.fits.find(field);
  if (it == m.fits.end()) {
    std::string list;
    for (const auto& kv : m.fits) list += (list.empty() ? "" : ", ") + kv.first;
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  std::string("'") + field + "' is not a fitted value of this material; fitted values: " + list,
                  "/materials/" + m.name + field);
  }
  *out = it->second;
  return ok(err);
}

entrain_status entrain_scheme_launch_reference_height(const entrain_scheme* s, int material,
                                                      double* height_d, entrain_error* err) {
  if (entrain_status st = check_material(s, material, err)) return st;
  if (!height_d) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "height_d is NULL");
  *height_d = s->s.materials[size_t(material)].p.launch_reference_height_d;
  return ok(err);
}

entrain_status entrain_scheme_domain(const entrain_scheme* s, int material, entrain_domain* out,
                                     entrain_error* err) {
  if (entrain_status st = check_material(s, material, err)) return st;
  if (!out) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "out is NULL");
  *out = entrain::detail::public_domain(s->s.materials[size_t(material)].domain);
  return ok(err);
}

entrain_status entrain_scheme_set_domain_policy(entrain_scheme* s, int policy, entrain_error* err) {
  if (!s) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "scheme is NULL");
  if (policy < ENTRAIN_DOMAIN_EXTRAPOLATE || policy > ENTRAIN_DOMAIN_REFUSE)
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "domain policy " + std::to_string(policy) +
                      " is not one of ENTRAIN_DOMAIN_EXTRAPOLATE (1), ENTRAIN_DOMAIN_CLAMP (2), "
                      "ENTRAIN_DOMAIN_REFUSE (3) (ENTRAIN_DOMAIN_SCHEME names a handle's policy in a call)");
  s->domain_policy.store(policy, std::memory_order_relaxed);
  return ok(err);
}

entrain_status entrain_scheme_get_domain_policy(const entrain_scheme* s, int* policy, entrain_error* err) {
  if (!s || !policy) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "scheme and policy must not be NULL");
  *policy = s->domain_policy.load(std::memory_order_relaxed);
  return ok(err);
}

entrain_status entrain_threshold(const entrain_scheme* s, int material, double diameter_m,
                                 int cohesion_kind, double cohesion_value,
                                 const entrain_constants* constants, double* u_star_t_m_s,
                                 entrain_error* err) {
  return entrain_threshold_with_policy(s, material, diameter_m, cohesion_kind, cohesion_value, constants,
                                       ENTRAIN_DOMAIN_SCHEME, u_star_t_m_s, err);
}

entrain_status entrain_threshold_with_policy(const entrain_scheme* s, int material, double diameter_m,
                                             int cohesion_kind, double cohesion_value,
                                             const entrain_constants* constants, int domain_policy,
                                             double* u_star_t_m_s, entrain_error* err) {
  if (entrain_status st = check_material(s, material, err)) return st;
  if (!u_star_t_m_s) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "u_star_t_m_s is NULL");
  *u_star_t_m_s = NAN;
  if (entrain_status st = check_constants(constants, err)) return st;
  if (!finite_positive(diameter_m))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "diameter_m must be finite and > 0, found " + fmt(diameter_m));
  if (cohesion_kind < ENTRAIN_COHESION_SCHEME_DEFAULT || cohesion_kind > ENTRAIN_COHESION_GAMMA_N_M)
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "cohesion_kind " + std::to_string(cohesion_kind) +
                      " is not one of ENTRAIN_COHESION_SCHEME_DEFAULT (0), _F_PHI_OVER_WEIGHT (1), "
                      "_F_PHI_N (2), _GAMMA_N_M (3)");
  if (cohesion_kind != ENTRAIN_COHESION_SCHEME_DEFAULT &&
      !(std::isfinite(cohesion_value) && cohesion_value >= 0.0))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "cohesion_value must be finite and >= 0, found " + fmt(cohesion_value));
  if (entrain_status st = check_call_policy("domain_policy", domain_policy, err)) return st;
  const entrain::detail::Material& m = s->s.materials[size_t(material)];
  const entrain_material_params& p = m.p;
  const entrain_constants& c = constants ? *constants : p.constants;
  if (!(p.particle_density_kg_m3 > c.air_density_kg_m3))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "constants.air_density_kg_m3 must be below the particle density " +
                      fmt(p.particle_density_kg_m3) + " kg/m^3");
  double gamma = entrain::detail::cohesion_gamma_N_m(p, diameter_m, c.gravity_m_s2, cohesion_kind, cohesion_value);
  double d = diameter_m;
  const int policy = call_policy(s, domain_policy);
  const entrain::detail::Placement pl = entrain::detail::place_threshold(p, m.domain, c.gravity_m_s2, policy,
                                                                         cohesion_kind, cohesion_value, d, gamma);
  if (pl.refused) return refuse(err, m, pl, policy);
  const double ut = entrain::detail::threshold_u_star(p, &m.threshold_table, c, d, gamma);
  if (!std::isfinite(ut))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  "the threshold is not finite for diameter " + fmt(diameter_m) + " m and cohesion " +
                      fmt(cohesion_value));
  *u_star_t_m_s = ut;
  return ok(err);
}

entrain_status entrain_rate(const entrain_scheme* s, int material, double diameter_m,
                            double u_star_m_s, double u_star_t_m_s, double* rate,
                            entrain_error* err) {
  return entrain_rate_with_policy(s, material, diameter_m, u_star_m_s, u_star_t_m_s, ENTRAIN_DOMAIN_SCHEME, rate, err);
}

entrain_status entrain_rate_with_policy(const entrain_scheme* s, int material, double diameter_m,
                                        double u_star_m_s, double u_star_t_m_s, int domain_policy,
                                        double* rate, entrain_error* err) {
  if (entrain_status st = check_material(s, material, err)) return st;
  if (!rate) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "rate_per_m2_s is NULL");
  *rate = NAN;
  if (!finite_positive(diameter_m))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "diameter_m must be finite and > 0, found " + fmt(diameter_m));
  if (!(std::isfinite(u_star_m_s) && u_star_m_s >= 0.0))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "u_star_m_s must be finite and >= 0, found " + fmt(u_star_m_s));
  if (!(std::isfinite(u_star_t_m_s) && u_star_t_m_s >= 0.0))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "u_star_t_m_s must be finite and >= 0, found " + fmt(u_star_t_m_s));
  const entrain::detail::Material& m = s->s.materials[size_t(material)];
  const entrain_material_params& p = m.p;
  if (p.rate_form != 0 && !(u_star_t_m_s > 0.0))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT,
                  std::string("u_star_t_m_s must be > 0 for the rate form ") +
                      std::string(entrain::detail::form_names::kRate.begin()[p.rate_form]) +
                      " (a power of u*/u*t), found " + fmt(u_star_t_m_s));
  if (entrain_status st = check_call_policy("domain_policy", domain_policy, err)) return st;
  double d = diameter_m, us = u_star_m_s, ut = u_star_t_m_s;
  const int policy = call_policy(s, domain_policy);
  entrain::detail::ThresholdBand band;
  const entrain::detail::Placement pl =
      entrain::detail::place_rate(p, &m.threshold_table, m.domain, p.constants, policy, false, band, d, us, ut);
  if (pl.refused) return refuse(err, m, pl, policy);
  const double r = entrain::detail::rate_per_m2_s(p, &m.rate_table, us, ut, d);
  if (!std::isfinite(r))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "the rate overflows for u* = " + fmt(u_star_m_s) +
                                                         " m/s and d = " + fmt(diameter_m) + " m");
  *rate = r;
  return ok(err);
}

entrain_status entrain_expected_count(const entrain_scheme* s, int material, double diameter_m,
                                      double u_star_m_s, double u_star_t_m_s, double area_m2,
                                      double dt_s, double* expected, entrain_error* err) {
  return entrain_expected_count_with_policy(s, material, diameter_m, u_star_m_s, u_star_t_m_s, area_m2, dt_s,
                                            ENTRAIN_DOMAIN_SCHEME, expected, err);
}

entrain_status entrain_expected_count_with_policy(const entrain_scheme* s, int material, double diameter_m,
                                                  double u_star_m_s, double u_star_t_m_s, double area_m2,
                                                  double dt_s, int domain_policy, double* expected,
                                                  entrain_error* err) {
  if (!expected) return report(err, ENTRAIN_ERR_NULL_ARGUMENT, "expected is NULL");
  *expected = NAN;
  if (!(std::isfinite(area_m2) && area_m2 >= 0.0))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "area_m2 must be finite and >= 0, found " + fmt(area_m2));
  if (!(std::isfinite(dt_s) && dt_s >= 0.0))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "dt_s must be finite and >= 0, found " + fmt(dt_s));
  double r = 0.0;
  if (entrain_status st =
          entrain_rate_with_policy(s, material, diameter_m, u_star_m_s, u_star_t_m_s, domain_policy, &r, err))
    return st;
  const double e = r * area_m2 * dt_s;
  if (!std::isfinite(e)) return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "the expected count overflows");
  *expected = e;
  return ok(err);
}

void entrain_options_init(entrain_options* o) {
  if (!o) return;
  o->launch_model = ENTRAIN_LAUNCH_SCHEME;
  o->transform = ENTRAIN_TRANSFORM_EXACT;
  o->check_inputs = 1;
  o->purpose = 0;
  o->super_particle_weight = 1.0;
  o->constants = nullptr;
  o->domain_policy = ENTRAIN_DOMAIN_SCHEME;
}

entrain_status entrain_sample_counts(const entrain_scheme* s, int material,
                                     const entrain_options* options, uint32_t seed, uint32_t step,
                                     const entrain_batch* batch, entrain_view u_star_m_s,
                                     entrain_view diameter_m, entrain_view u_star_t_m_s,
                                     entrain_view area_m2, double dt_s, entrain_out counts,
                                     entrain_out expected, size_t* n_bad, entrain_error* err) {
  if (n_bad) *n_bad = 0;
  if (entrain_status st = check_material(s, material, err)) return st;
  entrain_options o;
  if (entrain_status st = resolve_options(options, o, err)) return st;
  if (entrain_status st = check_batch(batch, err)) return st;
  if (entrain_status st = need_view(u_star_m_s.data, "u_star_m_s", err)) return st;
  if (entrain_status st = need_view(diameter_m.data, "diameter_m", err)) return st;
  if (entrain_status st = need_view(area_m2.data, "area_m2", err)) return st;
  if (entrain_status st = need_view(counts.data, "counts", err)) return st;
  if (!(std::isfinite(dt_s) && dt_s >= 0.0))
    return report(err, ENTRAIN_ERR_INVALID_ARGUMENT, "dt_s must be finite and >= 0, found " + fmt(dt_s));
  return guarded(err, [&]() -> entrain_status {
    entrain::detail::CountSetup cs{};
    cs.check = o.check_inputs != 0;
    cs.seed = seed;
    cs.purpose = o.purpose ? o.purpose : ENTRAIN_PURPOSE_COUNTS;
    cs.step = step;
    cs.dt_s = dt_s;
    cs.inv_weight = 1.0 / o.super_particle_weight;
    cs.own_threshold = u_star_t_m_s.data == nullptr;
    cs.p = s->s.materials[size_t(material)].p;
    cs.rate_table = &s->s.materials[size_t(material)].rate_table;
    cs.threshold_table = &s->s.materials[size_t(material)].threshold_table;
    cs.c = o.constants ? *o.constants : cs.p.constants;
    const entrain::detail::Material& m = s->s.materials[size_t(material)];
    cs.domain_policy = call_policy(s, o.domain_policy);
    cs.domain = &m.domain;
    const entrain::detail::Walk w{batch->n0, batch->n1, batch->id_base, batch->id_stride0,
                                  batch->id_stride1};
    entrain::detail::DomainTally tally;
    const size_t bad = entrain::detail::sample_counts(cs, w, u_star_m_s, diameter_m, u_star_t_m_s,
                                                      area_m2, counts, expected, tally);
    if (n_bad) *n_bad = bad + tally.clamped;
    if (bad + tally.clamped)
      return report(err, ENTRAIN_BAD_ELEMENTS,
                    std::to_string(bad - tally.refused) + " of " + std::to_string(batch->n0 * batch->n1) +
                        " cells had invalid input (u* or u*t not finite or < 0, d not finite or <= 0, "
                        "area not finite or < 0, or an overflowing mean); their counts are NaN" +
                        outside_words(tally, m, cs.domain_policy, "cells"));
    return ok(err);
  });
}

entrain_status entrain_sample_launch(const entrain_scheme* s, int material,
                                     const entrain_options* options, uint32_t seed, uint32_t step,
                                     const entrain_batch* batch, entrain_view u_star_m_s,
                                     entrain_view diameter_m, entrain_out u_m_s, entrain_out v_m_s,
                                     entrain_out w_m_s, size_t* n_bad, entrain_error* err) {
  if (n_bad) *n_bad = 0;
  if (entrain_status st = check_material(s, material, err)) return st;
  entrain_options o;
  if (entrain_status st = resolve_options(options, o, err)) return st;
  if (entrain_status st = check_batch(batch, err)) return st;
  if (entrain_status st = need_view(u_star_m_s.data, "u_star_m_s", err)) return st;
  if (entrain_status st = need_view(diameter_m.data, "diameter_m", err)) return st;
  if (entrain_status st = need_view(u_m_s.data, "u_m_s", err)) return st;
  if (entrain_status st = need_view(v_m_s.data, "v_m_s", err)) return st;
  if (entrain_status st = need_view(w_m_s.data, "w_m_s", err)) return st;
  return guarded(err, [&]() -> entrain_status {
    entrain::detail::LaunchSetup ls{};
    ls.model = o.launch_model;
    ls.transform = o.transform;
    ls.check = o.check_inputs != 0;
    ls.seed = seed;
    ls.purpose = o.purpose ? o.purpose : ENTRAIN_PURPOSE_LAUNCH;
    ls.step = step;
    ls.p = s->s.materials[size_t(material)].p;
    ls.gravity_m_s2 = o.constants ? o.constants->gravity_m_s2 : ls.p.constants.gravity_m_s2;
    ls.speed_weibull = ls.model == ENTRAIN_LAUNCH_SCHEME && ls.p.speed_shape == 1;
    ls.alpha_weibull = ls.model != ENTRAIN_LAUNCH_ANDERSON_HAFF && ls.p.alpha_shape == 1;
    const entrain::detail::Material& m = s->s.materials[size_t(material)];
    ls.domain_policy = call_policy(s, o.domain_policy);
    ls.domain = &m.domain;
    // A refused event is marked by the element checks, which refuse therefore turns on (the
    // good elements are the same bits either way).
    ls.check = ls.check || ls.domain_policy == ENTRAIN_DOMAIN_REFUSE;
    const entrain::detail::Walk w{batch->n0, batch->n1, batch->id_base, batch->id_stride0,
                                  batch->id_stride1};
    entrain::detail::DomainTally tally;
    const size_t bad = entrain::detail::sample_launch(ls, w, u_star_m_s, diameter_m, u_m_s, v_m_s, w_m_s, tally);
    if (n_bad) *n_bad = bad + tally.clamped;
    if (bad + tally.clamped)
      return report(err, ENTRAIN_BAD_ELEMENTS,
                    std::to_string(bad - tally.refused) + " of " + std::to_string(batch->n0 * batch->n1) +
                        " events had invalid input (u* not finite or < 0, d not finite or <= 0, or "
                        "a speed law a + b u* <= 0) or a non-finite result; their vectors are NaN" +
                        outside_words(tally, m, ls.domain_policy, "events"));
    return ok(err);
  });
}

}  // extern "C"
