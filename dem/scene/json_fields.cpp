#include "dem/scene/json_fields.hpp"

#include <cmath>

#include "common/json_fields.hpp"

namespace entrain::dem {

using nlohmann::json;

void check_keys(const json& obj, const std::string& pointer,
                std::initializer_list<std::string_view> allowed) {
  with_config_errors([&] { common::check_keys(obj, pointer, allowed); });
}

const json& required(const json& obj, const std::string& pointer, const std::string& key,
                     const std::string& expected) {
  return with_config_errors(
      [&]() -> const json& { return common::required(obj, pointer, key, expected); });
}

double get_number(const json& obj, const std::string& pointer, const std::string& key, double def,
                  const common::Range& r, const std::string& unit) {
  return with_config_errors([&] { return common::get_number_or(obj, pointer, key, def, r, unit); });
}

double get_number(const json& obj, const std::string& pointer, const std::string& key, double def,
                  double lo, double hi) {
  return get_number(obj, pointer, key, def, common::Range::closed(lo, hi));
}

std::int64_t get_int(const json& obj, const std::string& pointer, const std::string& key,
                     std::int64_t def, std::int64_t lo, std::int64_t hi) {
  auto it = obj.find(key);
  if (it == obj.end()) return def;
  const json& v = *it;
  const std::string where = common::child_pointer(pointer, key);
  const std::string allowed = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
    throw ConfigError(where + ": expected an integer in " + allowed + ", found " +
                      (v.is_number() ? v.dump() : std::string(common::json_type_name(v))));
  const double d = v.get<double>();
  if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
    throw ConfigError(where + ": must be in " + allowed + ", got " + common::format_number(d));
  return v.get<std::int64_t>();
}

bool get_bool(const json& obj, const std::string& pointer, const std::string& key, bool def) {
  return with_config_errors([&] { return common::get_bool_or(obj, pointer, key, def); });
}

std::string get_string(const json& obj, const std::string& pointer, const std::string& key,
                       const std::string& def) {
  auto it = obj.find(key);
  if (it == obj.end()) return def;
  return with_config_errors(
      [&] { return common::string_value(*it, common::child_pointer(pointer, key)); });
}

int get_choice(const json& obj, const std::string& pointer, const std::string& key, int def,
               std::initializer_list<std::string_view> allowed) {
  auto it = obj.find(key);
  if (it == obj.end()) return def;
  return with_config_errors(
      [&] { return common::choice_value(*it, common::child_pointer(pointer, key), allowed); });
}

Vec3 get_vec3(const json& obj, const std::string& pointer, const std::string& key, Vec3 def) {
  auto it = obj.find(key);
  if (it == obj.end()) return def;
  const json& v = *it;
  const std::string where = common::child_pointer(pointer, key);
  if (!v.is_array())
    throw ConfigError(where + ": expected an array of 3 numbers, found " + common::json_type_name(v));
  if (v.size() != 3)
    throw ConfigError(where + ": expected an array of 3 numbers, found " + std::to_string(v.size()) +
                      " elements");
  double c[3];
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number())
      throw ConfigError(where + ": expected an array of 3 numbers, element " + std::to_string(k) +
                        " is " + common::json_type_name(v[k]));
    c[k] = v[k].get<double>();
    if (!std::isfinite(c[k])) throw ConfigError(where + ": values must be finite");
  }
  return {c[0], c[1], c[2]};
}

}  // namespace entrain::dem
