// On-disk bed cache: a bed is stored as the engine's state file plus a small JSON record with
// the full key, the file size and a 64-bit FNV-1a checksum. A record whose key differs is never
// used; a state file whose size or checksum differs is rebuilt, not trusted.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "dem/bed/bed_builder.hpp"

namespace entrain::dem::bed {

/// Canonical text of every parameter that shapes the bed (and the procedure version).
std::string bed_key(const BedSpec& s);
/// 16 hex digits of FNV-1a 64 over bed_key: the file name stem.
std::string bed_key_hash(const BedSpec& s);

/// FNV-1a 64 of a file's bytes; throws RuntimeError if unreadable.
std::uint64_t file_checksum(const std::string& path, std::uint64_t& size_bytes);

struct CachedBed {
  std::string state_path;  ///< engine state of the calm bed (Engine::load_state)
  BedStats stats;
  bool from_cache = false;    ///< true: reused; false: built now
  std::string rebuild_reason; ///< why it was built: "absent", "size mismatch", ...
};

/// Returns the bed for spec from cache_dir, building (and storing) it when absent, stale or
/// corrupt. Creates cache_dir if needed. Writes are atomic (temporary file + rename).
CachedBed get_or_build_bed(const BedSpec& spec, const std::string& cache_dir,
                           const ProgressFn& progress = {});

/// The bed statistics as stored in the cache record (and reported by the commands).
nlohmann::json stats_to_json(const BedStats& s);

/// Checks a cached bed for spec without building: "" when valid, else the reason.
std::string check_cached_bed(const BedSpec& spec, const std::string& cache_dir);

}  // namespace entrain::dem::bed
