/** \file entrain.h
 * \brief entrain: aerodynamic entrainment scheme for saltation and LES host codes (C API).
 *
 * A scheme (docs/scheme-format.md) is loaded once into an immutable handle that every thread may
 * share. Deterministic calls give the threshold (seed Eq. 12), the rate (Eq. 13) and the expected
 * count per surface cell; batched stochastic calls give Poisson counts per cell and launch
 * vectors per grain from a counter-based generator (Random123 Philox4x32-10), so identical
 * inputs give bit-identical outputs whatever the thread count, batch split or rank layout.
 *
 * The library never aborts, exits or prints: every call returns an entrain_status and, where an
 * entrain_error* is given (it may be NULL), fills it with the code, a message and, for scheme
 * errors, the JSON pointer (and line/column for syntax errors). See docs/runtime.md.
 *
 * All physical quantities are SI; where a unit could be ambiguous it is in the name
 * (`diameter_m`, `u_star_m_s`, `rate_per_m2_s`). Materials are 0-based indices into the scheme. */
#ifndef ENTRAIN_ENTRAIN_H
#define ENTRAIN_ENTRAIN_H

#include <stddef.h>
#include <stdint.h>

#include "entrain/version.h"

/** The one export macro: the library is built with -fvisibility=hidden. */
#if defined(_WIN32)
#  if defined(ENTRAIN_BUILDING_LIBRARY)
#    define ENTRAIN_API __declspec(dllexport)
#  else
#    define ENTRAIN_API
#  endif
#else
#  define ENTRAIN_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Status codes, generated from entrain/status.def, the one list of them (`ENTRAIN_OK` = 0,
 * `ENTRAIN_BAD_ELEMENTS` = 1, then the errors; values are stable). Every call that can fail
 * returns one; entrain_status_name() and entrain_status_message() give its name and sentence:
 * \verbinclude status.def */
typedef enum entrain_status {
#define ENTRAIN_STATUS(name, value, message) ENTRAIN_##name = value,
#include "entrain/status.def"
#undef ENTRAIN_STATUS
  ENTRAIN_STATUS_END_ /**< one past the last code (not a status) */
} entrain_status;

/** Name of the scheme file format this library reads (the file's `"format"`). */
#define ENTRAIN_SCHEME_FORMAT_NAME "entrain-scheme"
/** Oldest scheme format version this library reads. */
#define ENTRAIN_SCHEME_FORMAT_VERSION_MIN 1
/** Newest scheme format version this library reads. */
#define ENTRAIN_SCHEME_FORMAT_VERSION_MAX 2

/** Size of entrain_error::message, the terminating NUL included. */
#define ENTRAIN_ERROR_MESSAGE_SIZE 512
/** Size of entrain_error::json_pointer, the terminating NUL included. */
#define ENTRAIN_ERROR_POINTER_SIZE 256

/** Filled by a failing call; owned by the caller (stack or heap, any thread). */
typedef struct entrain_error {
  int code;                                   /**< an entrain_status */
  int line;                                   /**< 1-based, syntax errors only; else 0 */
  int column;                                 /**< 1-based, syntax errors only; else 0 */
  char json_pointer[ENTRAIN_ERROR_POINTER_SIZE]; /**< RFC 6901 pointer into the scheme, or "" */
  char message[ENTRAIN_ERROR_MESSAGE_SIZE];   /**< what was wrong and what was expected */
} entrain_error;

/** A loaded scheme. Opaque, immutable after load; safe to share between threads. */
typedef struct entrain_scheme entrain_scheme;

/** Physical constants a host may own. Pass NULL wherever one is taken to use the scheme's own
 * (the values the scheme was fitted at). */
typedef struct entrain_constants {
  double gravity_m_s2;                 /**< g */
  double air_density_kg_m3;            /**< rho_f */
  double air_kinematic_viscosity_m2_s; /**< nu */
} entrain_constants;

/** How a cohesion value passed to entrain_threshold() is meant. */
typedef enum entrain_cohesion_kind {
  ENTRAIN_COHESION_SCHEME_DEFAULT = 0,   /**< the material's own rule and default; value ignored */
  ENTRAIN_COHESION_F_PHI_OVER_WEIGHT = 1, /**< F_phi in units of the grain weight G = m g */
  ENTRAIN_COHESION_F_PHI_N = 2,          /**< F_phi in newtons; gamma = F_phi / d */
  ENTRAIN_COHESION_GAMMA_N_M = 3         /**< gamma of Eq. 12 directly, N/m */
} entrain_cohesion_kind;

/** Which launch law a sampling call uses (entrain_options::launch_model). */
typedef enum entrain_launch_model {
  ENTRAIN_LAUNCH_SCHEME = 0,        /**< the scheme's lognormal speed, lognormal alpha, normal beta (or its version 2 shapes) */
  ENTRAIN_LAUNCH_ANDERSON_HAFF = 1, /**< classic: vertical launch at sqrt(2 g d) */
  ENTRAIN_LAUNCH_SPEED_3P3_USTAR = 2 /**< classic: speed 3.3 u*, angles from the scheme */
} entrain_launch_model;

/** Which transforms turn uniforms into samples (entrain_options::transform). Both are
 * deterministic everywhere. */
typedef enum entrain_transform {
  ENTRAIN_TRANSFORM_EXACT = 0, /**< 53-bit uniforms (two Philox blocks), libm log/exp/sin/cos */
  ENTRAIN_TRANSFORM_FAST = 1   /**< 32-bit uniforms (one Philox block), own vectorisable polynomials */
} entrain_transform;

/** What a call does with a point outside a material's calibrated domain (entrain_domain,
 * docs/runtime.md "Calibrated domain"). A handle has one (entrain_scheme_set_domain_policy(),
 * default ENTRAIN_DOMAIN_EXTRAPOLATE); a call may name its own (entrain_options::domain_policy,
 * the *_with_policy calls), ENTRAIN_DOMAIN_SCHEME taking the handle's. */
typedef enum entrain_domain_policy {
  ENTRAIN_DOMAIN_SCHEME = 0,      /**< per call only: the handle's policy */
  ENTRAIN_DOMAIN_EXTRAPOLATE = 1, /**< the laws as written at any point (no checks; a handle's default) */
  ENTRAIN_DOMAIN_CLAMP = 2,       /**< the laws at the nearest point of the domain */
  ENTRAIN_DOMAIN_REFUSE = 3       /**< ENTRAIN_ERR_OUTSIDE_DOMAIN; batched calls: NaN and counted */
} entrain_domain_policy;

/** Default purpose of entrain_sample_counts() (the second half of the Philox key). Any other
 * value is allowed (entrain_options::purpose). */
#define ENTRAIN_PURPOSE_COUNTS 1u
/** Default purpose of entrain_sample_launch(). */
#define ENTRAIN_PURPOSE_LAUNCH 2u

/** Options of the sampling calls; entrain_options_init() sets the defaults. */
typedef struct entrain_options {
  int launch_model;                   /**< entrain_launch_model; default ENTRAIN_LAUNCH_SCHEME */
  int transform;                      /**< entrain_transform; default ENTRAIN_TRANSFORM_EXACT */
  int check_inputs;                   /**< 1 (default): bad elements -> NaN and counted; 0: no checks */
  uint32_t purpose;                   /**< 0 (default): ENTRAIN_PURPOSE_COUNTS / _LAUNCH per call */
  double super_particle_weight;       /**< grains per computational particle, >= 1 (default 1) */
  const entrain_constants* constants; /**< NULL (default): the scheme's own */
  int domain_policy;                  /**< entrain_domain_policy; default ENTRAIN_DOMAIN_SCHEME (the handle's) */
} entrain_options;

/** A batch of n0 x n1 elements. Element (i0, i1), 0 <= i0 < n0, 0 <= i1 < n1, has the id
 * id_base + i0*id_stride0 + i1*id_stride1 (mod 2^64), which is the counter of its random draws:
 * give every surface cell (or every take-off event) one global id and the results do not depend
 * on how the domain is split into batches, threads or ranks. */
typedef struct entrain_batch {
  size_t n0;                       /**< elements along i0 */
  size_t n1;                       /**< elements along i1 (1 for a 1-D batch) */
  uint64_t id_base;                /**< id of element (0, 0) */
  int64_t id_stride0;              /**< id step along i0 */
  int64_t id_stride1;              /**< id step along i1 */
} entrain_batch;

/** A strided input view: element (i0, i1) is data[i0*stride0 + i1*stride1], strides in elements.
 * A C array a[n]: {a, 1, 0} with n1 = 1. A Fortran tile a(i:i+n0-1, j:j+n1-1) of a(ld, *):
 * {&a(i,j), 1, ld}. Stride 0 in both directions broadcasts one value. */
typedef struct entrain_view {
  const double* data;         /**< element (0, 0); NULL only where a call says so */
  ptrdiff_t stride0;          /**< step along i0, in elements */
  ptrdiff_t stride1;          /**< step along i1, in elements */
} entrain_view;

/** A strided output view, laid out as entrain_view. */
typedef struct entrain_out {
  double* data;               /**< element (0, 0); NULL only where a call says so */
  ptrdiff_t stride0;          /**< step along i0, in elements */
  ptrdiff_t stride1;          /**< step along i1, in elements */
} entrain_out;

/** A fitted value and what is known of it. lo = hi = NaN and n = 0 where the file says nothing. */
typedef struct entrain_fit_info {
  double value;   /**< the value, in the file's units */
  double ci95_lo; /**< lower end of its 95% interval */
  double ci95_hi; /**< upper end of its 95% interval */
  int64_t n;      /**< number of samples behind the value (take-offs, rate points or beds) */
} entrain_fit_info;

/** The internal form of a material after conversion (docs/scheme-format.md, "Conversions"). */
typedef struct entrain_material_params {
  double particle_density_kg_m3;   /**< rho_p */
  entrain_constants constants;     /**< the scheme's g, rho_f and nu */
  double A_N_sqrt;                 /**< A_N of Eq. 12 in the square-root form */
  int cohesion_rule;               /**< 0: gamma = F_phi / d; 1: constant gamma */
  double default_F_phi_over_weight; /**< rule 0: the material's default F_phi / G */
  double gamma_N_m;                /**< constant gamma (rule 1) */
  double xi;                       /**< Eq. 13 */
  int speed_rule;                  /**< 0: constant sigma_ln (median = a + b u*); 1: constant std, mean law; 2: constant std, median law */
  double speed_median_a_m_s;       /**< rule 0: median(u*) = a + b u*, the a */
  double speed_median_b;           /**< rule 0: the b */
  double speed_sigma_ln;           /**< rule 0 */
  double speed_a_m_s;              /**< rules 1, 2: the file's line a + b u*, the a */
  double speed_b;                  /**< rules 1, 2: the b */
  double speed_std_m_s;            /**< rules 1, 2: the file's std */
  double alpha_median_rad;         /**< lognormal alpha: median */
  double alpha_sigma_ln;           /**< lognormal alpha: log-width */
  double beta_mean_rad;            /**< normal beta: mean */
  double beta_std_rad;             /**< normal beta: standard deviation */
  int threshold_form;              /**< format version 2 forms (docs/scheme-format.md); a version 1 file gives
                                        form 0 / shape 0 in this and the fields below. 0: Eq. 12 (jia-wang-eq12); 1: eq12-cohesion-power; 2: eq12-diameter-power;
                                        3: eq12-diameter-powers; 4: a table of nodes (threshold-table: the nodes are in the file;
                                        A_N_sqrt, c_phi, n_phi, p_d, p_d0 NaN) */
  double threshold_c_phi;          /**< form 1: u*t^2 = A_N^2 ((rho_p-rho_f)/rho_f) g d (1 + c_phi (F_phi/G)^n_phi), the c_phi */
  double threshold_n_phi;          /**< form 1: the n_phi */
  int rate_form;                   /**< 0: Eq. 13 (shao-2008-eq13); 1: Eq. 13 times (u* / u*t)^m (eq13-ratio-power);
                                        2: form 1 times (u*t / sqrt(g d))^q (eq13-threshold-power);
                                        3: a table of nodes (power-table: the nodes are in the file; xi, m, q NaN) */
  double rate_m;                   /**< form 1's exponent m */
  int speed_shape;                 /**< 0: lognormal; 1: Weibull with median a + b u* (speed_median_*) and shape k */
  double speed_weibull_k;          /**< shape 1: the Weibull shape k */
  int alpha_shape;                 /**< 0: lognormal (alpha_median_rad, alpha_sigma_ln); 1: Weibull */
  double alpha_weibull_scale_rad;  /**< shape 1: the Weibull scale */
  double alpha_weibull_k;          /**< shape 1: the Weibull shape k */
  double launch_reference_height_d; /**< height of the launch point above the bed surface, in d */
  double rate_q;                   /**< rate form 2's exponent q of (u*t / sqrt(g d)) */
  double threshold_p_d;            /**< threshold forms 2, 3: form 1 times (d / 1 mm)^p_d */
  double threshold_p_d0;           /**< threshold form 3: form 2 with the root's cohesionless 1 replaced by (d / 1 mm)^(2 p_d0) */
} entrain_material_params;

/** Capacity of entrain_domain's level lists. */
#define ENTRAIN_DOMAIN_MAX_LEVELS 64
/** Where a material's laws were calibrated: the diameters and cohesions its campaign measured
 * and the u* of its rate runs (docs/scheme-format.md, "domain"). Axes a scheme does not state
 * are NaN (their level counts 0); a material whose file has no domain is known = 0. */
typedef struct entrain_domain {
  int known;                            /**< 1: the scheme states the domain; 0: domain unknown */
  double diameter_min_m;                /**< smallest measured diameter, m */
  double diameter_max_m;                /**< largest measured diameter, m */
  double F_phi_over_weight_min;         /**< weakest bond, in grain weights G = m g (the unit of ENTRAIN_COHESION_F_PHI_OVER_WEIGHT) */
  double F_phi_over_weight_max;         /**< strongest bond, in G */
  double u_star_over_threshold_min;     /**< rate runs' smallest u* / their bed's u*t */
  double u_star_over_threshold_max;     /**< rate runs' largest u* / their bed's u*t */
  double u_star_min_m_s;                /**< rate runs' smallest u* (the launch laws' range), m/s */
  double u_star_max_m_s;                /**< rate runs' largest u*, m/s */
  int n_diameters;                      /**< measured diameters, ascending (0: not stated) */
  double diameters_m[ENTRAIN_DOMAIN_MAX_LEVELS]; /**< the measured diameters, m */
  int n_F_phi_over_weight;              /**< measured cohesion levels, ascending (0: not stated) */
  double F_phi_over_weight[ENTRAIN_DOMAIN_MAX_LEVELS]; /**< the measured cohesion levels, G */
} entrain_domain;

/** \name Version
 * @{ */
/** \return "MAJOR.MINOR.PATCH" of the library. */
ENTRAIN_API const char* entrain_version_string(void);
/** \return MAJOR*10000 + MINOR*100 + PATCH. */
ENTRAIN_API int entrain_version_number(void);
/** @} */

/** \name Status
 * @{ */
/** \param status an entrain_status (any int).
 * \return its name, e.g. "ENTRAIN_ERR_SYNTAX"; "unknown" for a value that is none. */
ENTRAIN_API const char* entrain_status_name(int status);
/** \param status an entrain_status (any int).
 * \return one sentence saying what it means (status.def). */
ENTRAIN_API const char* entrain_status_message(int status);
/** @} */

/** \name Schemes
 * Loading, freeing and describing a scheme (docs/scheme-format.md). A handle is immutable after
 * load: share it between threads freely.
 * @{ */
/** Loads a scheme file.
 * \param path the file's path.
 * \param[out] out the new handle, or NULL on failure (free it with entrain_scheme_free()).
 * \param[out] err may be NULL; on failure the code, message, JSON pointer and line/column.
 * \return ENTRAIN_OK, ENTRAIN_ERR_IO, or the scheme error (syntax, field, range, version). */
ENTRAIN_API entrain_status entrain_scheme_load_file(const char* path, entrain_scheme** out,
                                                    entrain_error* err);
/** Loads a scheme from bytes in memory (e.g. read on rank 0 and broadcast).
 * \param data the JSON text (need not be NUL-terminated); NULL only with size 0.
 * \param size its length in bytes.
 * \param[out] out the new handle, or NULL on failure.
 * \param[out] err may be NULL; filled on failure.
 * \return as entrain_scheme_load_file(), without ENTRAIN_ERR_IO. */
ENTRAIN_API entrain_status entrain_scheme_load_buffer(const char* data, size_t size,
                                                      entrain_scheme** out, entrain_error* err);
/** Loads the seed's Table 3 (schemes/jia-wang-table3.json), compiled into the library.
 * \param[out] out the new handle.
 * \param[out] err may be NULL; filled on failure.
 * \return ENTRAIN_OK; ENTRAIN_ERR_NULL_ARGUMENT when out is NULL. */
ENTRAIN_API entrain_status entrain_scheme_load_default(entrain_scheme** out, entrain_error* err);
/** The text of the compiled-in default scheme.
 * \param[out] size may be NULL; receives the text's length in bytes.
 * \return the NUL-terminated JSON text, owned by the library. */
ENTRAIN_API const char* entrain_default_scheme_text(size_t* size);
/** Frees a handle.
 * \param scheme the handle; NULL is fine. */
ENTRAIN_API void entrain_scheme_free(entrain_scheme* scheme);

/** \param scheme a loaded scheme.
 * \return the scheme's `"name"`, owned by the handle; NULL for a NULL handle. */
ENTRAIN_API const char* entrain_scheme_name(const entrain_scheme* scheme);
/** \param scheme a loaded scheme.
 * \return its provenance's `"producer"`, owned by the handle; NULL for a NULL handle. */
ENTRAIN_API const char* entrain_scheme_producer(const entrain_scheme* scheme);
/** \param scheme a loaded scheme.
 * \return the number of materials; 0 for a NULL handle. */
ENTRAIN_API int entrain_scheme_material_count(const entrain_scheme* scheme);
/** \param scheme a loaded scheme.
 * \param material 0-based index.
 * \return the material's name, owned by the handle; NULL for a NULL handle or an index out of
 * range. */
ENTRAIN_API const char* entrain_scheme_material_name(const entrain_scheme* scheme, int material);
/** Finds a material by name.
 * \param scheme a loaded scheme.
 * \param name e.g. "sand".
 * \param[out] material its 0-based index; -1 when there is none.
 * \param[out] err may be NULL; names the materials the scheme has when it has no such one.
 * \return ENTRAIN_OK, ENTRAIN_ERR_UNKNOWN_MATERIAL or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_scheme_material_index(const entrain_scheme* scheme,
                                                         const char* name, int* material,
                                                         entrain_error* err);
/** The internal (converted) form of a material as a plain struct, e.g. to copy to a device. The
 * struct grew the version 2 fields at its end: a host that calls this must be rebuilt against
 * this header (the struct is copied whole into the caller's).
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param[out] out receives the parameters.
 * \param[out] err may be NULL; filled on failure.
 * \return ENTRAIN_OK, ENTRAIN_ERR_INVALID_ARGUMENT (material) or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_scheme_material_params(const entrain_scheme* scheme,
                                                          int material,
                                                          entrain_material_params* out,
                                                          entrain_error* err);
/** The format version of the document the scheme was loaded from.
 * \param scheme a loaded scheme, or NULL.
 * \return 1 or 2; 0 for NULL. */
ENTRAIN_API int entrain_scheme_format_version(const entrain_scheme* scheme);
/** The form a material's part follows, named as a version 2 file names it.
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param part "threshold" (jia-wang-eq12, eq12-cohesion-power, eq12-diameter-power,
 *        eq12-diameter-powers, threshold-table), "rate" (shao-2008-eq13, eq13-ratio-power, eq13-threshold-power,
 *        power-table), "cohesion" (F_phi_over_d, gamma_constant), "takeoff_speed" or
 *        "takeoff_angle_alpha" (lognormal, weibull). A version 1 file's laws give the first name
 *        of each list.
 * \param[out] name points into the scheme (valid until it is freed).
 * \param[out] err may be NULL.
 * \return ENTRAIN_OK, ENTRAIN_ERR_INVALID_ARGUMENT or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_scheme_material_form(const entrain_scheme* scheme, int material,
                                                        const char* part, const char** name,
                                                        entrain_error* err);
/** How many fitted values a material has (the fields entrain_scheme_fit_info takes).
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \return the count; 0 for a bad scheme or material. */
ENTRAIN_API int entrain_scheme_fit_count(const entrain_scheme* scheme, int material);
/** The field of a material's index-th fitted value, in byte order of the pointers.
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param index 0-based, below entrain_scheme_fit_count().
 * \return a JSON pointer relative to the material (valid until the scheme is freed); NULL for a
 *         bad scheme, material or index. */
ENTRAIN_API const char* entrain_scheme_fit_field(const entrain_scheme* scheme, int material,
                                                 int index);
/** A fitted value's 95% interval and sample count.
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param field JSON pointer relative to the material, e.g. "/rate/xi", "/takeoff_speed/location/b".
 * \param[out] out receives the value, interval and n.
 * \param[out] err may be NULL; lists the material's fitted values when field is none of them.
 * \return ENTRAIN_OK, ENTRAIN_ERR_INVALID_ARGUMENT or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_scheme_fit_info(const entrain_scheme* scheme, int material,
                                                   const char* field, entrain_fit_info* out,
                                                   entrain_error* err);

/** Height above the bed surface, in grain diameters, at which the material's launch vectors hold
 * (the fitting DEM's take-off criterion: grain centre that far above H_bed). A host inserts a
 * launched grain's centre there (docs/runtime.md). 1.0 for files that do not give it.
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param[out] height_d receives the height, in d.
 * \param[out] err may be NULL; filled on failure.
 * \return ENTRAIN_OK, ENTRAIN_ERR_INVALID_ARGUMENT (material) or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_scheme_launch_reference_height(const entrain_scheme* scheme,
                                                                  int material, double* height_d,
                                                                  entrain_error* err);
/** The calibrated domain of a material.
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param[out] out receives the domain; known = 0 for a file without one (domain unknown).
 * \param[out] err may be NULL; filled on failure.
 * \return ENTRAIN_OK, ENTRAIN_ERR_INVALID_ARGUMENT (material) or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_scheme_domain(const entrain_scheme* scheme, int material,
                                                 entrain_domain* out, entrain_error* err);
/** Sets the handle's domain policy. Set it before the handle is shared between threads: the field
 * is atomic, so a change while other threads call is no data race, but which policy those calls
 * see is unspecified (docs/runtime.md).
 * \param scheme a loaded scheme.
 * \param policy ENTRAIN_DOMAIN_EXTRAPOLATE (the default), _CLAMP or _REFUSE.
 * \param[out] err may be NULL; names the allowed values for any other policy.
 * \return ENTRAIN_OK, ENTRAIN_ERR_INVALID_ARGUMENT or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_scheme_set_domain_policy(entrain_scheme* scheme, int policy,
                                                            entrain_error* err);
/** The handle's domain policy.
 * \param scheme a loaded scheme.
 * \param[out] policy receives ENTRAIN_DOMAIN_EXTRAPOLATE, _CLAMP or _REFUSE.
 * \param[out] err may be NULL; filled on failure.
 * \return ENTRAIN_OK or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_scheme_get_domain_policy(const entrain_scheme* scheme, int* policy,
                                                            entrain_error* err);
/** @} */

/** \name Deterministic laws
 * These calls use the handle's domain policy; the *_with_policy forms take one per call (an
 * entrain_domain_policy, ENTRAIN_DOMAIN_SCHEME for the handle's). Under ENTRAIN_DOMAIN_REFUSE a
 * point outside the domain gives ENTRAIN_ERR_OUTSIDE_DOMAIN, the output NaN and a message naming
 * the field and the domain.
 * @{ */
/** Eq. 12: u*t = A_N sqrt(((rho_p - rho_f)/rho_f) g d + gamma/(rho_f d)), or the material's
 * version 2 threshold form.
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param diameter_m grain diameter d, finite and > 0.
 * \param cohesion_kind an entrain_cohesion_kind: how cohesion_value is meant.
 * \param cohesion_value finite and >= 0; ignored for ENTRAIN_COHESION_SCHEME_DEFAULT.
 * \param constants NULL: the scheme's g, rho_f, nu.
 * \param[out] u_star_t_m_s the threshold friction velocity; NaN on failure.
 * \param[out] err may be NULL; names the argument and its allowed range on failure.
 * \return ENTRAIN_OK, ENTRAIN_ERR_INVALID_ARGUMENT or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_threshold(const entrain_scheme* scheme, int material,
                                             double diameter_m, int cohesion_kind,
                                             double cohesion_value,
                                             const entrain_constants* constants,
                                             double* u_star_t_m_s, entrain_error* err);
/** entrain_threshold() under a per-call domain policy.
 * \param scheme as entrain_threshold().
 * \param material as entrain_threshold().
 * \param diameter_m as entrain_threshold().
 * \param cohesion_kind as entrain_threshold().
 * \param cohesion_value as entrain_threshold().
 * \param constants as entrain_threshold().
 * \param domain_policy an entrain_domain_policy (ENTRAIN_DOMAIN_SCHEME: the handle's).
 * \param[out] u_star_t_m_s as entrain_threshold().
 * \param[out] err as entrain_threshold().
 * \return as entrain_threshold(), or ENTRAIN_ERR_OUTSIDE_DOMAIN. */
ENTRAIN_API entrain_status entrain_threshold_with_policy(const entrain_scheme* scheme, int material,
                                                         double diameter_m, int cohesion_kind,
                                                         double cohesion_value,
                                                         const entrain_constants* constants,
                                                         int domain_policy, double* u_star_t_m_s,
                                                         entrain_error* err);
/** Eq. 13: N_e = xi u* (1 - u*t^2/u*^2) d^-3 grains m^-2 s^-1 for u* > u*t, else 0, or the
 * material's version 2 rate form (eq13-ratio-power needs u*t > 0).
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param diameter_m grain diameter d, finite and > 0.
 * \param u_star_m_s friction velocity u*, finite and >= 0.
 * \param u_star_t_m_s threshold u*t, finite and >= 0 (> 0 for the version 2 rate forms: pass
 *        the scheme's own, entrain_threshold()).
 * \param[out] rate_per_m2_s N_e in grains m^-2 s^-1; NaN on failure.
 * \param[out] err may be NULL; filled on failure.
 * \return ENTRAIN_OK, ENTRAIN_ERR_INVALID_ARGUMENT or ENTRAIN_ERR_NULL_ARGUMENT. */
ENTRAIN_API entrain_status entrain_rate(const entrain_scheme* scheme, int material,
                                        double diameter_m, double u_star_m_s,
                                        double u_star_t_m_s, double* rate_per_m2_s,
                                        entrain_error* err);
/** entrain_rate() under a per-call domain policy.
 * \param scheme as entrain_rate().
 * \param material as entrain_rate().
 * \param diameter_m as entrain_rate().
 * \param u_star_m_s as entrain_rate().
 * \param u_star_t_m_s as entrain_rate().
 * \param domain_policy an entrain_domain_policy (ENTRAIN_DOMAIN_SCHEME: the handle's).
 * \param[out] rate_per_m2_s as entrain_rate().
 * \param[out] err as entrain_rate().
 * \return as entrain_rate(), or ENTRAIN_ERR_OUTSIDE_DOMAIN. */
ENTRAIN_API entrain_status entrain_rate_with_policy(const entrain_scheme* scheme, int material,
                                                    double diameter_m, double u_star_m_s,
                                                    double u_star_t_m_s, int domain_policy,
                                                    double* rate_per_m2_s, entrain_error* err);
/** N_e A dt: the Poisson mean of grains entrained from a cell of area A in a step dt.
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param diameter_m as entrain_rate().
 * \param u_star_m_s as entrain_rate().
 * \param u_star_t_m_s as entrain_rate().
 * \param area_m2 the cell's area A, finite and >= 0.
 * \param dt_s the step dt, finite and >= 0.
 * \param[out] expected the mean count; NaN on failure.
 * \param[out] err may be NULL; filled on failure.
 * \return as entrain_rate(). */
ENTRAIN_API entrain_status entrain_expected_count(const entrain_scheme* scheme, int material,
                                                  double diameter_m, double u_star_m_s,
                                                  double u_star_t_m_s, double area_m2,
                                                  double dt_s, double* expected,
                                                  entrain_error* err);
/** entrain_expected_count() under a per-call domain policy.
 * \param scheme as entrain_expected_count().
 * \param material as entrain_expected_count().
 * \param diameter_m as entrain_expected_count().
 * \param u_star_m_s as entrain_expected_count().
 * \param u_star_t_m_s as entrain_expected_count().
 * \param area_m2 as entrain_expected_count().
 * \param dt_s as entrain_expected_count().
 * \param domain_policy an entrain_domain_policy (ENTRAIN_DOMAIN_SCHEME: the handle's).
 * \param[out] expected as entrain_expected_count().
 * \param[out] err as entrain_expected_count().
 * \return as entrain_expected_count(), or ENTRAIN_ERR_OUTSIDE_DOMAIN. */
ENTRAIN_API entrain_status entrain_expected_count_with_policy(const entrain_scheme* scheme, int material,
                                                              double diameter_m, double u_star_m_s,
                                                              double u_star_t_m_s, double area_m2,
                                                              double dt_s, int domain_policy,
                                                              double* expected, entrain_error* err);
/** @} */

/** \name Stochastic, batched
 * Counter-based draws (Philox4x32-10, key (seed, purpose), counter (id, step)): identical inputs
 * give bit-identical outputs whatever the thread count, batch split or rank layout.
 * @{ */
/** Sets the defaults: the scheme's launch law, the exact transform, checks on, the default
 * purposes, weight 1, the scheme's constants.
 * \param[out] options the struct to fill; NULL does nothing. */
ENTRAIN_API void entrain_options_init(entrain_options* options);

/** Poisson count of entrained (super-)particles per cell and step: mean N_e A dt / W, W the
 * super-particle weight. u_star_t.data == NULL: threshold from Eq. 12 with the material's default
 * cohesion. expected.data may be NULL; otherwise it receives the Poisson mean. *n_bad (may be NULL)
 * receives the number of bad elements, those outside the domain included (options.domain_policy:
 * refused ones are NaN, clamped ones hold the value at the nearest point of the domain); returns
 * ENTRAIN_BAD_ELEMENTS when there were any.
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param options NULL: the defaults of entrain_options_init().
 * \param seed the first half of the Philox key (the run's seed).
 * \param step the host's step number (part of the counter).
 * \param batch the cells and their ids.
 * \param u_star_m_s u* per cell.
 * \param diameter_m d per cell.
 * \param u_star_t_m_s u*t per cell, or data NULL for the scheme's own threshold.
 * \param area_m2 each cell's area.
 * \param dt_s the step, finite and >= 0.
 * \param[out] counts the counts, integral doubles; NaN for a bad cell.
 * \param[out] expected the Poisson means, or data NULL.
 * \param[out] n_bad may be NULL; the number of bad cells.
 * \param[out] err may be NULL; filled on failure and for bad elements.
 * \return ENTRAIN_OK, ENTRAIN_BAD_ELEMENTS (the batch went through), or the error of the first
 * bad argument (err names it and its allowed range). */
ENTRAIN_API entrain_status entrain_sample_counts(const entrain_scheme* scheme, int material,
                                                 const entrain_options* options, uint32_t seed,
                                                 uint32_t step, const entrain_batch* batch,
                                                 entrain_view u_star_m_s, entrain_view diameter_m,
                                                 entrain_view u_star_t_m_s, entrain_view area_m2,
                                                 double dt_s, entrain_out counts,
                                                 entrain_out expected, size_t* n_bad,
                                                 entrain_error* err);

/** Launch vector (u, v, w) in m/s per take-off event (x downwind, z up): speed, alpha = atan(w/u),
 * beta = atan(v/u). The vectors hold at the material's launch reference height
 * (entrain_scheme_launch_reference_height()). *n_bad as for entrain_sample_counts() (the domain of
 * a launch: d and u*).
 * \param scheme a loaded scheme.
 * \param material 0-based index.
 * \param options NULL: the defaults of entrain_options_init().
 * \param seed the first half of the Philox key.
 * \param step the host's step number.
 * \param batch the take-off events and their ids.
 * \param u_star_m_s u* per event.
 * \param diameter_m d per event.
 * \param[out] u_m_s downwind component; NaN for a bad event.
 * \param[out] v_m_s crosswind component.
 * \param[out] w_m_s vertical component.
 * \param[out] n_bad may be NULL; the number of bad events.
 * \param[out] err may be NULL; filled on failure and for bad elements.
 * \return as entrain_sample_counts(). */
ENTRAIN_API entrain_status entrain_sample_launch(const entrain_scheme* scheme, int material,
                                                 const entrain_options* options, uint32_t seed,
                                                 uint32_t step, const entrain_batch* batch,
                                                 entrain_view u_star_m_s, entrain_view diameter_m,
                                                 entrain_out u_m_s, entrain_out v_m_s,
                                                 entrain_out w_m_s, size_t* n_bad,
                                                 entrain_error* err);
/** @} */

#ifdef __cplusplus
}
#endif

#endif /* ENTRAIN_ENTRAIN_H */
