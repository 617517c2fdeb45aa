// Reading the fields of a DEM scene: the shared helpers of common/json_fields.hpp with their
// errors reported as ConfigError ("/material/friction: must be in [0, 10], got -1"), plus the
// readers only scenes need (3-vectors; integers, which a scene may write as 1e5).
// Every reader takes the object, the JSON pointer at which it sits and the key.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/field_error.hpp"
#include "common/range.hpp"
#include "dem/core/error.hpp"
#include "dem/core/vec3.hpp"

namespace entrain::dem {

/// Runs f; a common::FieldError it throws becomes a ConfigError with the same text.
template <class F>
decltype(auto) with_config_errors(F&& f) {
  try {
    return f();
  } catch (const common::FieldError& e) {
    throw ConfigError(e.what());
  }
}

/// Throws ConfigError for any key of obj not in allowed (naming the key and the allowed ones),
/// or if obj is not an object.
void check_keys(const nlohmann::json& obj, const std::string& pointer,
                std::initializer_list<std::string_view> allowed);

/// The value at obj[key]; ConfigError "missing required field" (saying what is expected) if
/// absent.
const nlohmann::json& required(const nlohmann::json& obj, const std::string& pointer,
                               const std::string& key, const std::string& expected);

/// Number at obj[key] (or def when absent), checked against r.
double get_number(const nlohmann::json& obj, const std::string& pointer, const std::string& key,
                  double def, const common::Range& r, const std::string& unit = "");
/// Number at obj[key] (or def when absent), checked in [lo, hi].
double get_number(const nlohmann::json& obj, const std::string& pointer, const std::string& key,
                  double def, double lo, double hi);

/// Integer at obj[key] (or def when absent) in [lo, hi]; a number with an integral value
/// (1e5) counts as an integer.
std::int64_t get_int(const nlohmann::json& obj, const std::string& pointer, const std::string& key,
                     std::int64_t def, std::int64_t lo, std::int64_t hi);

bool get_bool(const nlohmann::json& obj, const std::string& pointer, const std::string& key,
              bool def);

std::string get_string(const nlohmann::json& obj, const std::string& pointer,
                       const std::string& key, const std::string& def);

/// Index among allowed of the string at obj[key], or def when absent.
int get_choice(const nlohmann::json& obj, const std::string& pointer, const std::string& key,
               int def, std::initializer_list<std::string_view> allowed);

/// 3-vector [x, y, z] of finite numbers at obj[key], or def when absent.
Vec3 get_vec3(const nlohmann::json& obj, const std::string& pointer, const std::string& key,
              Vec3 def);

}  // namespace entrain::dem
