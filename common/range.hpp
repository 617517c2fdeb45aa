// An interval of allowed values with open or closed ends, and the one range check every
// parser and validator uses. A violation is a FieldError naming the field, the allowed interval
// and the value found.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/field_error.hpp"

namespace entrain::common {

/// Shortest round-trip form of a number for messages ("%.17g" trimmed by %g when exact).
inline std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

struct Range {
  double lo, hi;
  bool lo_closed, hi_closed;

  static constexpr Range closed(double lo, double hi) { return {lo, hi, true, true}; }
  static constexpr Range open_closed(double lo, double hi) { return {lo, hi, false, true}; }
  static constexpr Range closed_open(double lo, double hi) { return {lo, hi, true, false}; }

  /// Finite and inside the interval.
  bool contains(double v) const {
    return std::isfinite(v) && (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }
  /// "[lo, hi)" and the like, as the documents print it.
  std::string str() const {
    return std::string(lo_closed ? "[" : "(") + format_number(lo) + ", " + format_number(hi) +
           (hi_closed ? "]" : ")");
  }
};

/// Throws FieldError(out_of_range) unless v lies in r. `field` names the value the way the
/// caller's user knows it (a JSON pointer, or "case.material.friction").
inline void check_range(const std::string& field, double v, const Range& r,
                        const std::string& unit = "") {
  if (r.contains(v)) return;
  throw FieldError(std::isfinite(v) ? FieldProblem::out_of_range : FieldProblem::not_finite, field,
                   "must be in " + r.str() + (unit.empty() ? "" : " " + unit) + ", got " +
                       format_number(v));
}

}  // namespace entrain::common
