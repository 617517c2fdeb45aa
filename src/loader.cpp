// Scheme loader: parses a scheme document (docs/scheme-format.md) with nlohmann-json (private),
// validates every field and converts each accepted parameterization to the internal form.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/scheme_internal.hpp"

namespace entrain::detail {
namespace {

using json = nlohmann::json;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void fail(entrain_status code, const std::string& pointer, const std::string& msg) {
  throw Failure{code, pointer, msg};
}

// RFC 6901 escaping of one reference token.
std::string token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string child(const std::string& ptr, const std::string& key) { return ptr + "/" + token(key); }

const char* type_name(const json& j) {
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

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// An interval with open or closed ends, printed the way the docs print it.
struct Range {
  double lo, hi;
  bool lo_closed, hi_closed;
  bool contains(double v) const {
    return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }
  std::string str() const {
    return std::string(lo_closed ? "[" : "(") + fmt(lo) + ", " + fmt(hi) + (hi_closed ? "]" : ")");
  }
};

constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_object(const json& j, const std::string& ptr, const char* what) {
  if (!j.is_object())
    fail(ENTRAIN_ERR_WRONG_TYPE, ptr,
         std::string("expected ") + what + " (a JSON object), found " + type_name(j));
}

void check_keys(const json& j, const std::string& ptr, std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(ENTRAIN_ERR_UNKNOWN_FIELD, child(ptr, it.key()),
           "unknown field '" + it.key() + "'; allowed here: " + list);
    }
  }
}

const json& need(const json& obj, const std::string& ptr, const char* key, const std::string& what) {
  auto it = obj.find(key);
  if (it == obj.end())
    fail(ENTRAIN_ERR_MISSING_FIELD, child(ptr, key),
         std::string("missing required field '") + key + "': expected " + what);
  return *it;
}

double number_value(const json& j, const std::string& ptr, const Range& r, const std::string& what) {
  if (!j.is_number())
    fail(ENTRAIN_ERR_WRONG_TYPE, ptr, "expected " + what + " (a number), found " + type_name(j));
  double v = j.get<double>();
  if (!std::isfinite(v))
    fail(ENTRAIN_ERR_NOT_FINITE, ptr, "expected a finite number for " + what + ", found " + fmt(v));
  if (!r.contains(v))
    fail(ENTRAIN_ERR_OUT_OF_RANGE, ptr,
         what + " must lie in " + r.str() + ", found " + fmt(v));
  return v;
}

double number(const json& obj, const std::string& ptr, const char* key, const Range& r,
              const std::string& what) {
  return number_value(need(obj, ptr, key, what + " in " + r.str()), child(ptr, key), r, what);
}

std::string string_field(const json& obj, const std::string& ptr, const char* key,
                         const std::string& what) {
  const json& j = need(obj, ptr, key, what);
  if (!j.is_string())
    fail(ENTRAIN_ERR_WRONG_TYPE, child(ptr, key),
         "expected " + what + " (a string), found " + type_name(j));
  return j.get<std::string>();
}

int choice(const json& obj, const std::string& ptr, const char* key,
           std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) list += std::string(list.empty() ? "\"" : ", \"") + a + "\"";
  std::string s = string_field(obj, ptr, key, "one of " + list);
  int i = 0;
  for (const char* a : allowed) {
    if (s == a) return i;
    ++i;
  }
  fail(ENTRAIN_ERR_UNKNOWN_VALUE, child(ptr, key),
       "'" + s + "' is not allowed for '" + key + "'; expected one of " + list);
}

// A fitted value: a number or {"value", "ci95": [lo, hi], "n"}; records what is known.
class Fits {
 public:
  Fits(Material& m, std::string base) : m_(m), base_(std::move(base)) {}

  double get(const json& obj, const std::string& ptr, const char* key, const Range& r,
             const std::string& what) {
    const std::string p = child(ptr, key);
    const json& j = need(obj, ptr, key, what + " in " + r.str() + " (a number or {\"value\", \"ci95\", \"n\"})");
    entrain_fit_info info{kNaN, kNaN, kNaN, 0};
    if (j.is_object()) {
      check_keys(j, p, {"value", "ci95", "n"});
      info.value = number(j, p, "value", r, what);
      auto ci = j.find("ci95");
      if (ci != j.end()) {
        const std::string cp = child(p, "ci95");
        if (!ci->is_array() || ci->size() != 2)
          fail(ENTRAIN_ERR_WRONG_TYPE, cp, "expected ci95 as an array of two numbers [lo, hi], found " +
                                               std::string(type_name(*ci)));
        const Range any{-kInf, kInf, false, false};
        info.ci95_lo = number_value((*ci)[0], cp + "/0", any, "the lower 95% bound");
        info.ci95_hi = number_value((*ci)[1], cp + "/1", any, "the upper 95% bound");
        if (!(info.ci95_lo <= info.value && info.value <= info.ci95_hi))
          fail(ENTRAIN_ERR_OUT_OF_RANGE, cp,
               "ci95 must satisfy lo <= value <= hi, found [" + fmt(info.ci95_lo) + ", " +
                   fmt(info.ci95_hi) + "] around " + fmt(info.value));
      }
      auto n = j.find("n");
      if (n != j.end()) {
        const std::string np = child(p, "n");
        if (!n->is_number_integer())
          fail(ENTRAIN_ERR_WRONG_TYPE, np, "expected the sample count n as an integer >= 1, found " +
                                               std::string(type_name(*n)));
        const bool bad = n->is_number_unsigned()
                             ? (n->get<uint64_t>() == 0 || n->get<uint64_t>() > uint64_t(INT64_MAX))
                             : n->get<int64_t>() < 1;
        if (bad)
          fail(ENTRAIN_ERR_OUT_OF_RANGE, np, "the sample count n must be an integer >= 1");
        info.n = n->get<int64_t>();
      }
    } else {
      info.value = number_value(j, p, r, what);
    }
    m_.fits[p.substr(base_.size())] = info;
    return info.value;
  }

 private:
  Material& m_;
  std::string base_;
};

bool valid_material_name(const std::string& s) {
  if (s.empty() || s.size() > 63) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  return true;
}

Material parse_material(const std::string& name, const json& j, const std::string& ptr) {
  Material m;
  m.name = name;
  entrain_material_params& p = m.p;
  Fits fits(m, ptr);
  expect_object(j, ptr, "a material");
  check_keys(j, ptr, {"constants", "threshold", "cohesion", "rate", "takeoff_speed",
                      "takeoff_angle_alpha", "lateral_angle_beta"});

  {  // constants
    const std::string c = child(ptr, "constants");
    const json& o = need(j, ptr, "constants", "an object with the material's constants");
    expect_object(o, c, "the constants");
    check_keys(o, c, {"particle_density_kg_m3", "air_density_kg_m3", "gravity_m_s2",
                      "air_kinematic_viscosity_m2_s"});
    p.constants.air_density_kg_m3 =
        number(o, c, "air_density_kg_m3", {0, 100, false, true}, "the air density (kg/m^3)");
    p.particle_density_kg_m3 =
        number(o, c, "particle_density_kg_m3", {p.constants.air_density_kg_m3, 1e5, false, true},
               "the particle density (kg/m^3, above the air density)");
    p.constants.gravity_m_s2 = number(o, c, "gravity_m_s2", {0, 100, false, true}, "g (m/s^2)");
    p.constants.air_kinematic_viscosity_m2_s =
        number(o, c, "air_kinematic_viscosity_m2_s", {0, 1, false, true},
               "the air kinematic viscosity (m^2/s)");
  }
  {  // threshold, Eq. 12
    const std::string t = child(ptr, "threshold");
    const json& o = need(j, ptr, "threshold", "an object {\"law\", \"A_N\"}");
    expect_object(o, t, "the threshold law");
    check_keys(o, t, {"law", "A_N"});
    choice(o, t, "law", {"shao_lu_2000"});
    const std::string a = child(t, "A_N");
    const json& an = need(o, t, "A_N", "an object {\"form\", \"value\"}");
    expect_object(an, a, "A_N");
    check_keys(an, a, {"form", "value", "ci95", "n"});
    int form = choice(an, a, "form", {"sqrt", "squared"});
    // The fitted value sits in the A_N object itself next to "form".
    json value_only = an;
    value_only.erase("form");
    json holder = json::object();
    holder["A_N"] = value_only;
    double v = fits.get(holder, t, "A_N", {0, 10, false, true}, "A_N");
    if (form == 1) {  // squared form stores A_N^2
      v = std::sqrt(v);
      entrain_fit_info& fi = m.fits["/threshold/A_N"];
      fi.value = v;
      fi.ci95_lo = std::sqrt(fi.ci95_lo);
      fi.ci95_hi = std::sqrt(fi.ci95_hi);
    }
    p.A_N_sqrt = v;
  }
  {  // cohesion
    const std::string c = child(ptr, "cohesion");
    const json& o = need(j, ptr, "cohesion", "an object {\"rule\", ...}");
    expect_object(o, c, "the cohesion rule");
    int rule = choice(o, c, "rule", {"F_phi_over_d", "gamma_constant"});
    p.cohesion_rule = rule;
    if (rule == 0) {
      check_keys(o, c, {"rule", "default_F_phi_over_weight"});
      p.default_F_phi_over_weight = number(o, c, "default_F_phi_over_weight", {0, 1e6, true, true},
                                           "the default F_phi in units of the grain weight");
    } else {
      check_keys(o, c, {"rule", "gamma_N_m"});
      p.gamma_N_m = number(o, c, "gamma_N_m", {0, 1, true, true}, "gamma (N/m)");
    }
  }
  {  // rate, Eq. 13
    const std::string r = child(ptr, "rate");
    const json& o = need(j, ptr, "rate", "an object {\"law\", \"xi\"}");
    expect_object(o, r, "the rate law");
    check_keys(o, r, {"law", "xi"});
    choice(o, r, "law", {"shao_2008"});
    p.xi = fits.get(o, r, "xi", {0, 10, false, true}, "xi");
  }
  {  // take-off speed, Eq. 14
    const std::string s = child(ptr, "takeoff_speed");
    const json& o = need(j, ptr, "takeoff_speed", "an object {\"distribution\", \"location\", \"spread\"}");
    expect_object(o, s, "the take-off speed law");
    check_keys(o, s, {"distribution", "location", "spread"});
    choice(o, s, "distribution", {"lognormal"});
    const std::string l = child(s, "location");
    const json& lo = need(o, s, "location", "an object {\"statistic\", \"a_m_s\", \"b\"}");
    expect_object(lo, l, "the speed location law");
    check_keys(lo, l, {"statistic", "a_m_s", "b"});
    const bool mean = choice(lo, l, "statistic", {"median", "mean"}) == 1;
    const Range any{-1e3, 1e3, true, true};
    const double a = fits.get(lo, l, "a_m_s", any, "the intercept a (m/s)");
    const double b = fits.get(lo, l, "b", any, "the slope b");
    const std::string sp = child(s, "spread");
    const json& so = need(o, s, "spread", "an object {\"rule\", ...}");
    expect_object(so, sp, "the speed spread rule");
    const int rule = choice(so, sp, "rule",
                            {"constant_sigma_ln", "std_proportional_to_mean", "constant_std"});
    p.speed_a_m_s = a;
    p.speed_b = b;
    if (rule == 0 || rule == 1) {
      double sigma;
      double median_over_location;
      if (rule == 0) {
        check_keys(so, sp, {"rule", "sigma_ln"});
        sigma = fits.get(so, sp, "sigma_ln", {0, 5, false, true}, "sigma_ln");
        median_over_location = mean ? std::exp(-0.5 * sigma * sigma) : 1.0;
      } else {
        check_keys(so, sp, {"rule", "std_over_mean"});
        const double c = fits.get(so, sp, "std_over_mean", {0, 100, false, true}, "std/mean");
        sigma = std::sqrt(std::log1p(c * c));
        median_over_location = mean ? 1.0 / std::sqrt(1.0 + c * c) : 1.0;
      }
      p.speed_rule = 0;
      p.speed_sigma_ln = sigma;
      p.speed_median_a_m_s = a * median_over_location;
      p.speed_median_b = b * median_over_location;
    } else {
      check_keys(so, sp, {"rule", "std_m_s"});
      p.speed_std_m_s = fits.get(so, sp, "std_m_s", {0, 1e3, false, true}, "the speed std (m/s)");
      p.speed_rule = mean ? 1 : 2;
      p.speed_sigma_ln = kNaN;
      p.speed_median_a_m_s = kNaN;
      p.speed_median_b = kNaN;
    }
    if (a <= 0.0 && b <= 0.0)
      fail(ENTRAIN_ERR_OUT_OF_RANGE, l,
           "the speed location a + b u* must be positive for some u* >= 0; found a = " + fmt(a) +
               ", b = " + fmt(b));
  }
  {  // take-off angle alpha, Eq. 14
    const std::string s = child(ptr, "takeoff_angle_alpha");
    const json& o = need(j, ptr, "takeoff_angle_alpha", "an object {\"distribution\", \"parameterization\", ...}");
    expect_object(o, s, "the alpha law");
    choice(o, s, "distribution", {"lognormal"});
    const int par = choice(o, s, "parameterization", {"median_sigma_ln", "mean_std"});
    if (par == 0) {
      check_keys(o, s, {"distribution", "parameterization", "median_deg", "sigma_ln"});
      p.alpha_median_rad = kDeg * fits.get(o, s, "median_deg", {0, 90, false, false}, "the alpha median (deg)");
      p.alpha_sigma_ln = fits.get(o, s, "sigma_ln", {0, 5, false, true}, "the alpha sigma_ln");
    } else {
      check_keys(o, s, {"distribution", "parameterization", "mean_deg", "std_deg"});
      const double m = fits.get(o, s, "mean_deg", {0, 90, false, false}, "the alpha mean (deg)");
      const double sd = fits.get(o, s, "std_deg", {0, 1e3, false, true}, "the alpha std (deg)");
      const double c = sd / m;
      p.alpha_sigma_ln = std::sqrt(std::log1p(c * c));
      p.alpha_median_rad = kDeg * m / std::sqrt(1.0 + c * c);
    }
  }
  {  // lateral angle beta, Eq. 15
    const std::string s = child(ptr, "lateral_angle_beta");
    const json& o = need(j, ptr, "lateral_angle_beta", "an object {\"distribution\", \"mean_deg\", \"std_deg\"}");
    expect_object(o, s, "the beta law");
    check_keys(o, s, {"distribution", "mean_deg", "std_deg"});
    choice(o, s, "distribution", {"normal"});
    p.beta_mean_rad = kDeg * fits.get(o, s, "mean_deg", {-90, 90, false, false}, "the beta mean (deg)");
    p.beta_std_rad = kDeg * fits.get(o, s, "std_deg", {0, 1e3, false, true}, "the beta std (deg)");
  }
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
    return "/" + (f.array ? std::to_string(f.count) : token(f.key));
  }
  std::vector<Frame> frames_;
};

Scheme parse_scheme(const char* data, size_t size) {
  json doc;
  PathTracker tracker;
  try {
    doc = json::parse(data, data + size, std::ref(tracker));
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

  expect_object(doc, "", "a scheme document");
  check_keys(doc, "", {"format", "version", "name", "description", "provenance", "notes", "materials"});
  {
    std::string format = string_field(doc, "", "format", "\"" ENTRAIN_SCHEME_FORMAT_NAME "\"");
    if (format != ENTRAIN_SCHEME_FORMAT_NAME)
      fail(ENTRAIN_ERR_UNKNOWN_FORMAT, "/format",
           "format '" + format + "' is not \"" ENTRAIN_SCHEME_FORMAT_NAME "\"");
  }
  {
    const json& v = need(doc, "", "version", "an integer version");
    if (!v.is_number_integer())
      fail(ENTRAIN_ERR_WRONG_TYPE, "/version",
           std::string("expected the format version as an integer, found ") + type_name(v));
    const bool neg = v.is_number_integer() && !v.is_number_unsigned() && v.get<int64_t>() < 0;
    if (neg || v.get<uint64_t>() < ENTRAIN_SCHEME_FORMAT_VERSION_MIN ||
        v.get<uint64_t>() > ENTRAIN_SCHEME_FORMAT_VERSION_MAX)
      fail(ENTRAIN_ERR_UNKNOWN_VERSION, "/version",
           "format version " + v.dump() + " is not supported; this library reads versions " +
               std::to_string(ENTRAIN_SCHEME_FORMAT_VERSION_MIN) + " to " +
               std::to_string(ENTRAIN_SCHEME_FORMAT_VERSION_MAX));
  }
  Scheme s;
  s.name = string_field(doc, "", "name", "the scheme's name, a non-empty string");
  if (s.name.empty()) fail(ENTRAIN_ERR_OUT_OF_RANGE, "/name", "the scheme's name must not be empty");
  if (doc.contains("description") && !doc["description"].is_string())
    fail(ENTRAIN_ERR_WRONG_TYPE, "/description",
         std::string("expected a string, found ") + type_name(doc["description"]));
  if (doc.contains("notes")) {
    const json& n = doc["notes"];
    if (!n.is_array())
      fail(ENTRAIN_ERR_WRONG_TYPE, "/notes", std::string("expected an array of strings, found ") + type_name(n));
    for (size_t i = 0; i < n.size(); ++i)
      if (!n[i].is_string())
        fail(ENTRAIN_ERR_WRONG_TYPE, "/notes/" + std::to_string(i),
             std::string("expected a string, found ") + type_name(n[i]));
  }
  {
    const json& pv = need(doc, "", "provenance", "an object {\"producer\", \"date\", \"settings\", \"seeds\"}");
    expect_object(pv, "/provenance", "the provenance");
    check_keys(pv, "/provenance", {"producer", "date", "settings", "seeds"});
    s.producer = string_field(pv, "/provenance", "producer", "what produced the file (a string)");
    std::string date = string_field(pv, "/provenance", "date", "an ISO 8601 date (a string)");
    if (date.size() < 10 || date[4] != '-' || date[7] != '-')
      fail(ENTRAIN_ERR_OUT_OF_RANGE, "/provenance/date",
           "expected an ISO 8601 date YYYY-MM-DD[Thh:mm:ssZ], found '" + date + "'");
    if (pv.contains("settings") && !pv["settings"].is_object())
      fail(ENTRAIN_ERR_WRONG_TYPE, "/provenance/settings",
           std::string("expected an object, found ") + type_name(pv["settings"]));
    if (pv.contains("seeds")) {
      const json& sd = pv["seeds"];
      if (!sd.is_array())
        fail(ENTRAIN_ERR_WRONG_TYPE, "/provenance/seeds",
             std::string("expected an array of non-negative integers, found ") + type_name(sd));
      for (size_t i = 0; i < sd.size(); ++i)
        if (!sd[i].is_number_unsigned())
          fail(sd[i].is_number_integer() ? ENTRAIN_ERR_OUT_OF_RANGE : ENTRAIN_ERR_WRONG_TYPE,
               "/provenance/seeds/" + std::to_string(i),
               std::string("expected a non-negative integer seed, found ") + sd[i].dump());
    }
  }
  const json& mats = need(doc, "", "materials", "an object with one entry per material");
  expect_object(mats, "/materials", "the materials");
  if (mats.empty())
    fail(ENTRAIN_ERR_OUT_OF_RANGE, "/materials", "expected at least one material");
  for (auto it = mats.begin(); it != mats.end(); ++it) {
    const std::string ptr = child("/materials", it.key());
    if (!valid_material_name(it.key()))
      fail(ENTRAIN_ERR_OUT_OF_RANGE, ptr,
           "material name '" + it.key() + "' must be 1-63 characters of [a-z0-9_-]");
    s.materials.push_back(parse_material(it.key(), it.value(), ptr));
  }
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
