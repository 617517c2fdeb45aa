// Reading JSON objects field by field: unknown keys refused, types and ranges checked, every
// error a FieldError at the field's JSON pointer (RFC 6901) saying what is allowed there. Used by
// every parser of the project (scheme, scene, experiment case, campaign).
#pragma once

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/field_error.hpp"
#include "common/range.hpp"

namespace entrain::common {

using json = nlohmann::json;

/// The pointer of `key` inside the object at `pointer`, with RFC 6901 escaping of '~' and '/'.
inline std::string child_pointer(const std::string& pointer, std::string_view key) {
  std::string out = pointer == "/" ? std::string() : pointer;
  out += '/';
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

/// "an object", "a string", ...: the JSON type of a value, for messages.
inline const char* json_type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "an integer";
    case json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

/// `j` must be an object whose keys are all in `allowed`.
inline void check_keys(const json& j, const std::string& pointer,
                       std::initializer_list<std::string_view> allowed) {
  if (!j.is_object())
    throw FieldError(FieldProblem::wrong_type, pointer,
                     std::string("expected an object, found ") + json_type_name(j));
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), std::string_view(it.key())) != allowed.end())
      continue;
    std::string list;
    for (std::string_view a : allowed) (list += list.empty() ? "" : ", ") += a;
    throw FieldError(FieldProblem::unknown_field, child_pointer(pointer, it.key()),
                     "unknown field '" + it.key() + "' (allowed: " + list + ")");
  }
}

/// The value of a required field.
inline const json& required(const json& obj, const std::string& pointer, std::string_view key,
                            const std::string& expected) {
  auto it = obj.find(std::string(key));
  if (it == obj.end())
    throw FieldError(FieldProblem::missing_field, child_pointer(pointer, key),
                     "missing required field '" + std::string(key) + "': expected " + expected);
  return *it;
}

/// A number in `r` at `pointer`.
inline double number_value(const json& v, const std::string& pointer, const Range& r,
                           const std::string& unit = "") {
  if (!v.is_number())
    throw FieldError(FieldProblem::wrong_type, pointer,
                     std::string("expected a number in ") + r.str() +
                         (unit.empty() ? "" : " " + unit) + ", found " + json_type_name(v));
  check_range(pointer, v.get<double>(), r, unit);
  return v.get<double>();
}

/// A required number field in `r`.
inline double get_number(const json& obj, const std::string& pointer, std::string_view key,
                         const Range& r, const std::string& unit = "") {
  const json& v = required(obj, pointer, key, "a number in " + r.str() + (unit.empty() ? "" : " " + unit));
  return number_value(v, child_pointer(pointer, key), r, unit);
}

/// An optional number field in `r`; `fallback` when absent.
inline double get_number_or(const json& obj, const std::string& pointer, std::string_view key,
                            double fallback, const Range& r, const std::string& unit = "") {
  auto it = obj.find(std::string(key));
  if (it == obj.end()) return fallback;
  return number_value(*it, child_pointer(pointer, key), r, unit);
}

/// An integer in [lo, hi] at `pointer`.
inline std::int64_t integer_value(const json& v, const std::string& pointer, std::int64_t lo,
                                  std::int64_t hi) {
  const std::string allowed = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer())
    throw FieldError(FieldProblem::wrong_type, pointer,
                     "expected an integer in " + allowed + ", found " + json_type_name(v));
  const std::int64_t x = v.get<std::int64_t>();
  if (x < lo || x > hi)
    throw FieldError(FieldProblem::out_of_range, pointer,
                     "must be in " + allowed + ", got " + std::to_string(x));
  return x;
}

/// An optional boolean field.
inline bool get_bool_or(const json& obj, const std::string& pointer, std::string_view key,
                        bool fallback) {
  auto it = obj.find(std::string(key));
  if (it == obj.end()) return fallback;
  if (!it->is_boolean())
    throw FieldError(FieldProblem::wrong_type, child_pointer(pointer, key),
                     std::string("expected true or false, found ") + json_type_name(*it));
  return it->get<bool>();
}

/// A string at `pointer`.
inline std::string string_value(const json& v, const std::string& pointer,
                                const std::string& expected = "a string") {
  if (!v.is_string())
    throw FieldError(FieldProblem::wrong_type, pointer,
                     "expected " + expected + ", found " + json_type_name(v));
  return v.get<std::string>();
}

/// Index of the string field's value among `allowed`.
inline int choice_value(const json& v, const std::string& pointer,
                        std::initializer_list<std::string_view> allowed) {
  std::string list;
  for (std::string_view a : allowed) ((list += list.empty() ? "\"" : ", \"") += a) += "\"";
  const std::string s = string_value(v, pointer, "one of " + list);
  int i = 0;
  for (std::string_view a : allowed) {
    if (s == a) return i;
    ++i;
  }
  throw FieldError(FieldProblem::unknown_value, pointer,
                   "'" + s + "' is not allowed; expected one of " + list);
}

}  // namespace entrain::common
