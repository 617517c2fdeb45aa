#include "dem/bed/bed_cache.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "common/hash.hpp"
#include "dem/core/error.hpp"

namespace entrain::dem::bed {

namespace {

constexpr const char* kProcedureVersion = "entrain-bed-v1";

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

BedStats stats_from(const nlohmann::json& j) {
  BedStats s;
  s.grains = j.at("grains").get<std::int64_t>();
  s.trimmed_total = j.at("trimmed_total").get<std::int64_t>();
  s.h0_m = j.at("h0_m").get<double>();
  s.surface_first_calm_m = j.at("surface_first_calm_m").get<double>();
  s.porosity = j.at("porosity").get<double>();
  s.coordination = j.at("coordination").get<double>();
  s.porosity_untrimmed = j.at("porosity_untrimmed").get<double>();
  s.coordination_untrimmed = j.at("coordination_untrimmed").get<double>();
  s.h_bed_m = j.at("h_bed_m").get<double>();
  s.solid_volume_m3 = j.at("solid_volume_m3").get<double>();
  s.simulated_time_s = j.at("simulated_time_s").get<double>();
  s.steps = j.at("steps").get<std::int64_t>();
  s.particle_steps = j.at("particle_steps").get<double>();
  s.wall_s = j.at("wall_s").get<double>();
  return s;
}

std::string stem(const BedSpec& s, const std::string& dir) {
  return (std::filesystem::path(dir) / ("bed-" + bed_key_hash(s))).string();
}

// "" when the record and state file for spec are valid; the reason otherwise.
std::string check(const BedSpec& spec, const std::string& dir, BedStats* stats) {
  const std::string base = stem(spec, dir);
  std::ifstream meta(base + ".json");
  if (!meta) return "absent";
  nlohmann::json j;
  try {
    meta >> j;
  } catch (const std::exception&) {
    return "record unreadable";
  }
  try {
    if (j.at("key").get<std::string>() != bed_key(spec)) return "key mismatch";
    const std::string state = base + ".state";
    std::error_code ec;
    const auto size = std::filesystem::file_size(state, ec);
    if (ec) return "state file absent";
    if (size != j.at("state_size").get<std::uint64_t>()) return "size mismatch";
    std::uint64_t sz = 0;
    if (hex16(file_checksum(state, sz)) != j.at("state_fnv1a64").get<std::string>())
      return "checksum mismatch";
    if (stats) *stats = stats_from(j.at("stats"));
  } catch (const RuntimeError&) {
    return "state file unreadable";
  } catch (const std::exception&) {
    return "record incomplete";
  }
  return "";
}

}  // namespace

nlohmann::json stats_to_json(const BedStats& s) {
  return {{"grains", s.grains},
          {"trimmed_total", s.trimmed_total},
          {"h0_m", s.h0_m},
          {"surface_first_calm_m", s.surface_first_calm_m},
          {"porosity", s.porosity},
          {"coordination", s.coordination},
          {"porosity_untrimmed", s.porosity_untrimmed},
          {"coordination_untrimmed", s.coordination_untrimmed},
          {"h_bed_m", s.h_bed_m},
          {"solid_volume_m3", s.solid_volume_m3},
          {"simulated_time_s", s.simulated_time_s},
          {"steps", s.steps},
          {"particle_steps", s.particle_steps},
          {"wall_s", s.wall_s}};
}

std::string bed_key(const BedSpec& s) {
  std::ostringstream k;
  const Material& m = s.material;
  k << kProcedureVersion << ";rho=" << num(m.density_kg_m3) << ";E=" << num(m.youngs_modulus_Pa)
    << ";kstar=" << num(m.stiffness_ratio) << ";mu=" << num(m.friction)
    << ";beta_n=" << num(m.damping_normal) << ";beta_s=" << num(m.damping_tangential)
    << ";d=" << num(s.diameter_m) << ";box=" << num(s.box_x_d) << "," << num(s.box_y_d) << ","
    << num(s.box_z_d) << ";N=" << s.grain_count << ";seed=" << s.seed
    << ";h0_rule=" << (s.h0_rule == H0Rule::fixed ? "fixed" : "from_bed")
    << ";h0_d=" << num(s.h0_d) << ";trims=" << s.trims << ";calm=" << num(s.calm_threshold)
    << ";dt_fraction=" << num(s.dt_fraction) << ";insert_height_d=" << num(s.insert_height_d)
    << ";max_calm_time_s=" << num(s.max_calm_time_s) << ";g=" << num(s.gravity_m_s2)
    << ";threads=" << s.threads;  // thread count changes the summation order, hence the bed
  if (s.sleep.enabled)
    k << ";sleep=" << num(s.sleep.speed_v_ref) << "," << num(s.sleep.force_G) << ","
      << num(s.sleep.wake_force_G) << "," << num(s.sleep.hold_t_ref);
  return k.str();
}

std::string bed_key_hash(const BedSpec& s) { return hex16(common::fnv1a64(bed_key(s))); }

std::uint64_t file_checksum(const std::string& path, std::uint64_t& size_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RuntimeError("bed cache: cannot read " + path);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw RuntimeError("bed cache: cannot read " + path);
  const std::string content = bytes.str();
  size_bytes = content.size();
  return common::fnv1a64(content);
}

std::string check_cached_bed(const BedSpec& spec, const std::string& cache_dir) {
  validate_bed_spec(spec);
  return check(spec, cache_dir, nullptr);
}

CachedBed get_or_build_bed(const BedSpec& spec, const std::string& cache_dir,
                           const ProgressFn& progress) {
  validate_bed_spec(spec);
  CachedBed out;
  const std::string base = stem(spec, cache_dir);
  out.state_path = base + ".state";
  const std::string reason = check(spec, cache_dir, &out.stats);
  if (reason.empty()) {
    out.from_cache = true;
    return out;
  }
  out.rebuild_reason = reason;
  std::error_code ec;
  std::filesystem::create_directories(cache_dir, ec);
  if (ec) throw RuntimeError("bed cache: cannot create directory " + cache_dir + ": " + ec.message());
  Engine e = build_bed(spec, out.stats, progress);
  // Temporary names unique to this process, then rename: readers never see a partial file.
  const std::string tag = ".tmp." + std::to_string(::getpid());
  e.save_state(out.state_path + tag);
  std::uint64_t size = 0;
  const std::uint64_t sum = file_checksum(out.state_path + tag, size);
  nlohmann::json j = {{"key", bed_key(spec)},
                      {"state_size", size},
                      {"state_fnv1a64", hex16(sum)},
                      {"stats", stats_to_json(out.stats)}};
  {
    std::ofstream m(base + ".json" + tag);
    m << j.dump(2) << "\n";
    if (!m) throw RuntimeError("bed cache: cannot write " + base + ".json" + tag);
  }
  std::filesystem::rename(out.state_path + tag, out.state_path, ec);
  if (!ec) std::filesystem::rename(base + ".json" + tag, base + ".json", ec);
  if (ec) throw RuntimeError("bed cache: cannot store the bed in " + cache_dir + ": " + ec.message());
  return out;
}

}  // namespace entrain::dem::bed
