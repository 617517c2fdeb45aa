#include "calibrate/study/study_run.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "calibrate/core/store.hpp"

namespace entrain::cal::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double thread_cpu_s() {
  // RUSAGE_THREAD: the calling worker's own CPU time, so that concurrent cases and other
  // users of a shared machine do not enter a case's cost (wall time does see them).
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

json q_to_json(const Quantities& q) {
  json j = json::object();
  for (int i = 0; i < kQuantityCount; ++i) j[quantity_name(i)] = std::isfinite(q.v[i]) ? json(q.v[i]) : json(nullptr);
  return j;
}

Quantities q_from_json(const json& j, const std::string& field) {
  if (!j.is_object()) throw StudyError(field + " must be an object");
  Quantities q;
  for (int i = 0; i < kQuantityCount; ++i) {
    if (!j.contains(quantity_name(i))) throw StudyError(field + "/" + quantity_name(i) + " is missing");
    const json& v = j[quantity_name(i)];
    if (v.is_null()) continue;
    if (!v.is_number()) throw StudyError(field + "/" + quantity_name(i) + " must be a number or null");
    q.v[i] = v.get<double>();
  }
  return q;
}

// Beside the calibration store (which refuses foreign files in its directory).
std::string cpu_path(const std::string& cpu_dir, const std::string& id) {
  return (fs::path(cpu_dir) / (id + ".json")).string();
}

// Measures each case's thread CPU time around the real runner and records it before the case
// result is saved (execute saves after run returns), so every saved case has its CPU time.
class CpuTimingRunner final : public CaseRunner {
 public:
  CpuTimingRunner(std::unique_ptr<CaseRunner> inner, std::string run) : inner_(std::move(inner)), run_(std::move(run)) {}
  std::string name() const override { return inner_->name(); }
  CaseResult run(const CaseSpec& spec, const Campaign& campaign, const CaseProgressFn& progress) override {
    const double c0 = thread_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    CaseResult r = inner_->run(spec, campaign, progress);
    const double cpu = thread_cpu_s() - c0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_file_atomic(cpu_path(run_, spec.id), json{{"id", spec.id}, {"cpu_s", cpu}, {"wall_s", wall}}.dump(1) + "\n");
    return r;
  }

 private:
  std::unique_ptr<CaseRunner> inner_;
  std::string run_;
};

// The study's progress and its ETA: the elapsed time scaled by the predicted cost of what is
// left over the predicted cost of what this run has done.
class ProgressTracker {
 public:
  ProgressTracker(const StudyDefinition& d, const std::vector<ConfigResult>& done, const StudyOptions& options)
      : options_(options), t_start_(std::chrono::steady_clock::now()) {
    prog_.configs_total = d.configs.size();
    prog_.configs_resumed = done.size();
    prog_.configs_done = done.size();
    for (const StudyConfig& c : d.configs)
      if (!is_done(done, c.name)) remaining_cost_ += predicted_cost(d, c);
  }

  void report() const {
    if (options_.on_progress) options_.on_progress(prog_);
  }

  // Progress inside configuration `name`, of predicted cost `cost`.
  void config_progress(const std::string& name, double cost, const ExecProgress& e) {
    if (!options_.on_progress) return;
    prog_.current = name;
    prog_.current_cases_total = e.total;
    prog_.current_cases_done = e.already_done + e.done;
    prog_.running = e.running;
    prog_.elapsed_s = elapsed();
    double frac = e.total > 0 ? static_cast<double>(e.already_done + e.done) / static_cast<double>(e.total) : 0.0;
    if (e.eta_s >= 0.0 && e.elapsed_s + e.eta_s > 0.0) frac = e.elapsed_s / (e.elapsed_s + e.eta_s);
    const double work = done_cost_ + frac * cost;
    prog_.eta_s = work > 0.0 && prog_.elapsed_s > 1.0 ? prog_.elapsed_s * (remaining_cost_ - work) / work : -1.0;
    options_.on_progress(prog_);
  }

  void config_finished(const ConfigResult& r, double cost) {
    done_cost_ += cost;
    ++prog_.configs_done;
    prog_.current.clear();
    prog_.running.clear();
    prog_.elapsed_s = elapsed();
    prog_.eta_s = done_cost_ > 0.0 ? prog_.elapsed_s * (remaining_cost_ - done_cost_) / done_cost_ : -1.0;
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s (%.1f CPU s)", r.name.c_str(), r.cpu_s);
    prog_.last_finished = buf;
  }

  static bool is_done(const std::vector<ConfigResult>& done, const std::string& n) {
    for (const ConfigResult& r : done)
      if (r.name == n) return true;
    return false;
  }

 private:
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
  }

  const StudyOptions& options_;
  const std::chrono::steady_clock::time_point t_start_;
  StudyProgress prog_;
  double remaining_cost_ = 0.0;
  double done_cost_ = 0.0;  // predicted cost of what this run has finished
};

// The CPU times recorded for the cases of a configuration, in the cases' order.
std::vector<double> case_cpu_times(const std::vector<CaseResult>& results, const std::string& cpu_dir,
                                   const std::string& run) {
  std::vector<double> cpu;
  for (const CaseResult& k : results) {
    const std::string p = cpu_path(cpu_dir, k.id);
    if (!fs::exists(p))
      throw StudyError(p + ": CPU time of case " + k.id + " is missing; delete " + run + " to recompute the configuration");
    try {
      cpu.push_back(json::parse(read_file(p)).at("cpu_s").get<double>());
    } catch (const json::exception& e) {
      throw StudyError(p + ": malformed CPU record (" + e.what() + ")");
    }
  }
  return cpu;
}

// Runs (or resumes) one configuration's campaign and summarises it.
ConfigResult run_config(const StudyDefinition& d, const StudyConfig& c, const std::string& out_dir,
                        const RunnerFactory& make_runner, const StudyOptions& options, ProgressTracker& progress) {
  const Campaign campaign = campaign_of(d, c);
  const std::string run = run_dir(out_dir, c.name);
  const std::string cpu_dir = (fs::path(out_dir) / "cpu" / c.name).string();
  fs::create_directories(cpu_dir);
  const ResultStore store = ResultStore::open_or_create(run, campaign);
  // Each configuration builds its own beds (its own cache), so its CPU time includes them.
  RunnerContext ctx;
  ctx.store_dir = store.dir();
  ctx.bed_cache_dir = (fs::path(run) / "bed-cache").string();
  CpuTimingRunner runner(make_runner(campaign, ctx), cpu_dir);
  const std::vector<CaseSpec> cases = enumerate_cases(campaign);
  const double cost = predicted_cost(d, c);

  ExecOptions eo;
  eo.threads = options.threads;
  eo.progress_interval_s = options.progress_interval_s;
  eo.on_progress = [&](const ExecProgress& e) { progress.config_progress(c.name, cost, e); };
  const ExecSummary s = execute(campaign, cases, store, runner, eo);
  if (s.failed > 0) {
    std::string list;
    for (const std::string& e : s.errors) list += "\n  " + e;
    throw StudyError("configuration \"" + c.name + "\": " + std::to_string(s.failed) +
                     " cases failed (finished ones are saved; a rerun retries the others):" + list);
  }
  const std::vector<CaseResult> results = store.load_all();
  ConfigResult r = summarise(d, c, results, case_cpu_times(results, cpu_dir, run));
  write_file_atomic(result_path(out_dir, c.name), to_json(r).dump(1) + "\n");
  progress.config_finished(r, cost);
  return r;
}

}  // namespace

json to_json(const ConfigResult& r) {
  return json{{"format", "entrain-accuracy-study-result"},
              {"version", 1},
              {"name", r.name},
              {"hash", r.hash},
              {"config", r.config},
              {"value", q_to_json(r.value)},
              {"rel_se", q_to_json(r.rel_se)},
              {"cpu_s", r.cpu_s},
              {"case_wall_s", r.case_wall_s},
              {"bed_wall_s", r.bed_wall_s},
              {"particle_steps", r.particle_steps},
              {"cases", r.cases},
              {"thresholds_found", r.thresholds_found},
              {"takeoffs", r.takeoffs},
              {"note", r.note}};
}

ConfigResult config_result_from_json(const json& j) {
  auto need = [&](const char* k) -> const json& {
    if (!j.is_object() || !j.contains(k)) throw StudyError(std::string("field ") + k + " is missing");
    return j[k];
  };
  if (need("format") != "entrain-accuracy-study-result") throw StudyError("format must be \"entrain-accuracy-study-result\"");
  if (need("version") != 1) throw StudyError("version must be 1");
  ConfigResult r;
  try {
    r.name = need("name").get<std::string>();
    r.hash = need("hash").get<std::string>();
    r.config = need("config");
    r.cpu_s = need("cpu_s").get<double>();
    r.case_wall_s = need("case_wall_s").get<double>();
    r.bed_wall_s = need("bed_wall_s").get<double>();
    r.particle_steps = need("particle_steps").get<double>();
    r.cases = need("cases").get<std::size_t>();
    r.thresholds_found = need("thresholds_found").get<std::size_t>();
    r.takeoffs = need("takeoffs").get<std::size_t>();
    r.note = j.value("note", "");
  } catch (const json::exception& e) {
    throw StudyError(std::string("malformed field: ") + e.what());
  }
  r.value = q_from_json(need("value"), "value");
  r.rel_se = q_from_json(need("rel_se"), "rel_se");
  return r;
}

std::string result_path(const std::string& out_dir, const std::string& config) {
  return (fs::path(out_dir) / "results" / (config + ".json")).string();
}

std::string run_dir(const std::string& out_dir, const std::string& config) {
  return (fs::path(out_dir) / "runs" / config).string();
}

std::vector<ConfigResult> load_finished(const std::string& out_dir, const StudyDefinition& d) {
  std::vector<ConfigResult> out;
  for (const StudyConfig& c : d.configs) {
    const std::string path = result_path(out_dir, c.name);
    if (!fs::exists(path)) continue;
    ConfigResult r;
    try {
      r = config_result_from_json(json::parse(read_file(path)));
    } catch (const std::exception& e) {
      throw StudyError(path + ": not a study result (" + e.what() + "); delete it to recompute the configuration");
    }
    const std::string h = config_hash(d, c);
    if (r.hash != h || r.name != c.name)
      throw StudyError(path + ": computed for another definition of configuration \"" + c.name + "\" (hash " +
                       r.hash + ", now " + h + "); use a new --out directory, or delete results/" + c.name +
                       ".json and runs/" + c.name + "/ to recompute it");
    out.push_back(std::move(r));
  }
  return out;
}

double predicted_cost(const StudyDefinition& d, const StudyConfig& c) {
  const AccuracyPreset& p = c.preset;
  const double grains = p.grains_per_d2 * p.box_x_d * p.box_y_d;
  // Bed building is about 0.2 s simulated; the threshold search takes about six probes.
  const double sim_s = 0.2 + 6.0 * p.threshold_window_s +
                       static_cast<double>(d.case_spec.u_star_factors.size()) * p.rate_duration_s;
  return grains * sim_s / p.dt_fraction * p.repeats;
}

ConfigResult summarise(const StudyDefinition& d, const StudyConfig& c, const std::vector<CaseResult>& cases,
                       const std::vector<double>& case_cpu_s) {
  if (cases.size() != case_cpu_s.size())
    throw std::invalid_argument("summarise: " + std::to_string(cases.size()) + " cases but " +
                                std::to_string(case_cpu_s.size()) + " CPU times");
  ConfigResult r;
  r.name = c.name;
  r.hash = config_hash(d, c);
  r.config = config_to_json(c);
  std::vector<fit::BedRecord> beds;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const CaseResult& k = cases[i];
    beds.push_back(to_bed_record(k));
    r.cpu_s += case_cpu_s[i];
    r.case_wall_s += k.wall_s;
    r.bed_wall_s += k.bed_wall_s;
    r.particle_steps += k.particle_steps;
    r.thresholds_found += k.threshold_found ? 1 : 0;
    for (const RateRecord& q : k.rates) r.takeoffs += q.takeoffs.size();
  }
  r.cases = cases.size();
  // Each configuration has its own bed cache, so a cached bed was built by an earlier,
  // interrupted attempt at this configuration whose CPU time was lost with it.
  std::size_t cached = 0;
  for (const CaseResult& k : cases) cached += k.bed_from_cache ? 1 : 0;
  if (cached > 0)
    r.note = std::to_string(cached) + " of " + std::to_string(cases.size()) +
             " beds came from an interrupted attempt's cache: the CPU time leaves out building them";
  if (beds.empty()) throw StudyError("configuration \"" + c.name + "\" has no finished cases");
  // A configuration too coarse to determine the fit (e.g. no take-offs) is a result too: its
  // quantities stay NaN and the note says why, rather than losing the measured cost.
  try {
    r.value = quantities_of(beds, d.case_spec.u_star_eval_m_s);
    r.rel_se = bootstrap_relative_se(beds, d.case_spec.u_star_eval_m_s, d.bootstrap_replicates,
                                     d.bootstrap_seed);
  } catch (const std::invalid_argument& e) {
    r.value = Quantities();
    r.rel_se = Quantities();
    r.note += std::string(r.note.empty() ? "" : "; ") + "fit failed: " + e.what();
  }
  return r;
}

std::vector<ConfigResult> run_study(const StudyDefinition& d, const std::string& out_dir,
                                    const RunnerFactory& make_runner, const StudyOptions& options) {
  validate_definition(d);
  if (options.threads < 1 || options.threads > 4096)
    throw StudyError("threads must be in [1, 4096], got " + std::to_string(options.threads));
  fs::create_directories(fs::path(out_dir) / "results");
  write_file_atomic((fs::path(out_dir) / "study.json").string(), definition_to_json(d).dump(1) + "\n");

  std::vector<ConfigResult> done = load_finished(out_dir, d);
  ProgressTracker progress(d, done, options);
  progress.report();
  // The reference first: the noise floor and every error need it.
  std::vector<const StudyConfig*> order;
  for (const StudyConfig& c : d.configs)
    if (c.name == d.reference) order.push_back(&c);
  for (const StudyConfig& c : d.configs)
    if (c.name != d.reference) order.push_back(&c);
  for (const StudyConfig* c : order) {
    if (ProgressTracker::is_done(done, c->name)) continue;
    done.push_back(run_config(d, *c, out_dir, make_runner, options, progress));
    progress.report();
  }
  // Definition order.
  std::vector<ConfigResult> out;
  for (const StudyConfig& c : d.configs)
    for (ConfigResult& r : done)
      if (r.name == c.name) out.push_back(r);
  return out;
}

}  // namespace entrain::cal::study
