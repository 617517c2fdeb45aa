// The result store: one directory per campaign, one file per finished case, each written
// atomically (temporary file, fsync, rename), so a campaign killed at any moment loses no
// finished case and never leaves a half-written one. The directory is bound to the campaign's
// hash: results of a changed campaign are refused, never mixed.
//
//   <dir>/store.json      {"format": "entrain-calibration-store", "version": 1, "campaign_hash",
//                          "campaign_file" (the file the campaign was started from; absent for
//                          the embedded campaign)}
//   <dir>/campaign.json   the normalised campaign
//   <dir>/cases/<id>.json {"campaign_hash", "case": CaseResult}
#pragma once

#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "calibrate/core/campaign.hpp"
#include "calibrate/core/results.hpp"

namespace entrain::cal {

class StoreError : public std::runtime_error {
 public:
  explicit StoreError(const std::string& what) : std::runtime_error(what) {}
};

// Writes text to path atomically (temp file in the same directory + fsync + rename).
void write_file_atomic(const std::string& path, const std::string& text);
std::string read_file(const std::string& path);  // StoreError if unreadable

class ResultStore {
 public:
  // Creates the store for this campaign, or opens it if it already holds this campaign.
  // Throws StoreError if the directory holds another campaign (different hash) or is not a
  // store but not empty.
  // campaign_file: the file the campaign was read from ("" for the embedded one), kept by a new
  // store so that every way of finishing the campaign (one process, ranks, merged shards, a
  // later fit) names the same file in the scheme's provenance; an existing store keeps its own.
  static ResultStore open_or_create(const std::string& dir, const Campaign& c,
                                    const std::string& campaign_file = "");
  // Opens an existing store read-write; its campaign comes from its campaign.json.
  static ResultStore open_existing(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const std::string& hash() const { return hash_; }
  const Campaign& campaign() const { return campaign_; }
  const std::string& campaign_file() const { return campaign_file_; }

  // Ids of the cases with a valid result file. Files that cannot be read as this campaign's
  // results are listed in `problems` (and not counted as finished).
  std::set<std::string> finished(std::vector<std::string>* problems = nullptr) const;
  bool has(const std::string& id) const;
  // Thread-safe; atomic on disk.
  void save(const CaseResult& r) const;
  CaseResult load(const std::string& id) const;
  // All finished results, sorted by id.
  std::vector<CaseResult> load_all() const;
  std::string case_path(const std::string& id) const;

 private:
  ResultStore(std::string dir, std::string hash, Campaign c)
      : dir_(std::move(dir)), hash_(std::move(hash)), campaign_(std::move(c)) {}
  std::string dir_;
  std::string hash_;
  Campaign campaign_;
  std::string campaign_file_;
};

// Default output directory of a campaign: calibration-<name>-<first 8 hex of the hash>.
std::string default_store_dir(const Campaign& c);

}  // namespace entrain::cal
