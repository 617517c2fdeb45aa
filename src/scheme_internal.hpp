// Internal form of a loaded scheme (docs/scheme-format.md, "Conversions"). Not installed.
#pragma once

#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "entrain/entrain.h"
#include "src/domain.hpp"
#include "src/physics.hpp"

namespace entrain::detail {

struct Material {
  std::string name;
  entrain_material_params p{};
  RateTable rate_table;  // rate form 3's nodes (empty otherwise)
  ThresholdTable threshold_table;  // threshold form 4's nodes (empty otherwise)
  std::map<std::string, entrain_fit_info> fits;  // key: pointer relative to the material
  Domain domain;  // where the laws were calibrated (known = false: the file states none)
};

struct Scheme {
  std::string name;
  std::string producer;
  int version = 1;  // the file's format version
  std::vector<Material> materials;
};

// Thrown inside the library only; the C API turns it into a status and an entrain_error.
struct Failure {
  entrain_status code;
  std::string pointer;
  std::string message;
  int line = 0;
  int column = 0;
};

// Parses and validates a scheme document; throws Failure.
Scheme parse_scheme(const char* data, size_t size);

void fill_error(entrain_error* err, const Failure& f);

}  // namespace entrain::detail

// The handle is the internal scheme itself, and the one thing a host may change on it: the
// domain policy, set before the handle is shared (atomic, so that a later change is no data
// race; docs/runtime.md, "Calibrated domain").
struct entrain_scheme {
  entrain::detail::Scheme s;
  std::atomic<int> domain_policy{ENTRAIN_DOMAIN_EXTRAPOLATE};
};
