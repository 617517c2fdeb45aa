// Running the cases of a campaign: the runner interface, the selection of this process's
// cases (shards, MPI ranks), the worker threads and the progress they report.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "calibrate/core/campaign.hpp"
#include "calibrate/core/results.hpp"
#include "calibrate/core/store.hpp"

namespace entrain::cal {

// Progress inside one case: a stage name and the done fraction of the whole case in [0, 1].
using CaseProgressFn = std::function<void(const std::string& stage, double fraction)>;

// Runs one case. Implementations must allow concurrent calls for cases of different beds
// (execute() never runs two cases of one bed at once).
class CaseRunner {
 public:
  virtual ~CaseRunner() = default;
  virtual std::string name() const = 0;
  virtual CaseResult run(const CaseSpec& spec, const Campaign& campaign,
                         const CaseProgressFn& progress) = 0;
};

struct RunnerContext {
  std::string store_dir;
  std::string bed_cache_dir;  // where a runner keeps reusable beds (default <store_dir>/bed-cache)
};
using RunnerFactory = std::function<std::unique_ptr<CaseRunner>(const Campaign&, const RunnerContext&)>;

struct Partition {
  int index = 0;  // 0-based
  int count = 1;
};
// Parses "i/N" (0 <= i < N <= 100000); throws std::invalid_argument naming the allowed range.
Partition parse_shard(const std::string& text);

// The cases of one part: whole beds (all cases of one bed_key) are dealt round-robin over the
// parts, so a bed is built once. Shard and MPI rank compose: the shard's cases are dealt again
// over the ranks.
std::vector<CaseSpec> select_cases(const std::vector<CaseSpec>& all, Partition shard, Partition rank);

struct ExecProgress {
  std::size_t total = 0;          // cases of this process
  std::size_t already_done = 0;   // found finished in the store at start
  std::size_t done = 0;           // finished in this run
  std::size_t failed = 0;
  double elapsed_s = 0.0;
  double cases_per_hour = 0.0;    // throughput of this run (fractions of running cases counted)
  double eta_s = -1.0;            // -1: unknown yet
  std::vector<std::string> running;  // "id (stage, 40%)"
  std::string last_finished;
};

struct ExecOptions {
  int threads = 1;                 // worker threads, each runs one bed's cases at a time
  double progress_interval_s = 2.0;
  std::function<void(const ExecProgress&)> on_progress;  // called from the calling thread
};

struct ExecSummary {
  std::size_t total = 0, already_done = 0, done = 0, failed = 0;
  std::vector<std::string> errors;  // "id: message"
  double wall_s = 0.0;
};

// Runs every case of `cases` that the store does not hold yet and saves each as it finishes.
// A failing case is reported in the summary and not saved (a rerun retries it).
ExecSummary execute(const Campaign& campaign, const std::vector<CaseSpec>& cases,
                    const ResultStore& store, CaseRunner& runner, const ExecOptions& options);

}  // namespace entrain::cal
