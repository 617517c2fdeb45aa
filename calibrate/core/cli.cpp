#include "calibrate/core/cli.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "calibrate/core/estimate.hpp"
#include "calibrate/core/report.hpp"
#include "calibrate/core/scheme_domain.hpp"
#include "calibrate/core/scheme_writer.hpp"
#include "calibrate/core/threshold_definitions.hpp"

#ifdef ENTRAIN_HAVE_MPI
#include <mpi.h>
#endif

namespace entrain::cal {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// MPI only when launched by mpirun/srun (their environment), so a plain run never starts it.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv) {
#ifdef ENTRAIN_HAVE_MPI
    const char* vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"};
    bool launched = false;
    for (const char* v : vars) launched = launched || std::getenv(v) != nullptr;
    if (launched) {
      MPI_Init(&argc, &argv);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      active_ = true;
    }
#else
    (void)argc;
    (void)argv;
#endif
  }
  ~MpiSession() {
#ifdef ENTRAIN_HAVE_MPI
    if (active_) MPI_Finalize();
#endif
  }
  int rank() const { return rank_; }
  int size() const { return size_; }
  void barrier() const {
#ifdef ENTRAIN_HAVE_MPI
    if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }
  long sum(long v) const {
#ifdef ENTRAIN_HAVE_MPI
    long out = v;
    if (active_) MPI_Allreduce(&v, &out, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    return out;
#else
    return v;
#endif
  }

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

std::string duration_text(double s) {
  if (!(s >= 0.0) || !std::isfinite(s)) return "?";
  char buf[64];
  const long t = std::lround(s);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

void print_progress(const ExecProgress& p, const std::string& who) {
  std::string running;
  for (const auto& r : p.running) running += (running.empty() ? "" : "; ") + r;
  const std::size_t done = p.already_done + p.done;
  std::fprintf(stderr, "[%s] %zu/%zu cases done (%zu resumed, %zu failed) | %.1f cases/h | elapsed %s | ETA %s%s%s\n",
               who.c_str(), done, p.total, p.already_done, p.failed, p.cases_per_hour,
               duration_text(p.elapsed_s).c_str(), duration_text(p.eta_s).c_str(),
               running.empty() ? "" : " | running: ", running.c_str());
}

struct Finalize {
  bool report = true;
  bool allow_incomplete = false;
  std::string campaign_path;
};

// Results that determine no scheme (a threshold study) still get their report: thresholds,
// figures against the published curves, cost.
void report_without_scheme(const ResultStore& store, const fit::SchemeFit& sf, const std::string& program) {
  try {
    const ReportSummary rs = write_report(store, sf, json(), (fs::path(store.dir()) / "report").string());
    std::fprintf(stderr, "%s: report without a scheme written to %s\n", program.c_str(), rs.summary_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: report failed: %s\n", program.c_str(), e.what());
  }
}

// Fits the store's results and writes scheme.json (and the report); returns the exit status.
int finalize(const ResultStore& store, const Finalize& f, const std::string& program) {
  const Campaign& c = store.campaign();
  const auto cases = enumerate_cases(c);
  std::vector<CaseResult> results = store.load_all();
  std::set<std::string> have;
  for (const auto& r : results) have.insert(r.id);
  std::size_t missing = 0;
  for (const auto& s : cases) missing += have.count(s.id) ? 0 : 1;
  if (missing > 0 && !f.allow_incomplete) {
    std::fprintf(stderr, "%s: %zu of %zu cases are not in \"%s\" yet; run the remaining shards and merge, "
                 "or pass --allow-incomplete to fit what is there\n",
                 program.c_str(), missing, cases.size(), store.dir().c_str());
    return 1;
  }
  if (results.empty()) {
    std::fprintf(stderr, "%s: no finished cases in \"%s\"\n", program.c_str(), store.dir().c_str());
    return 1;
  }
  std::vector<fit::BedRecord> beds;
  for (const auto& r : results) beds.push_back(to_bed_record(r));
  fit::SchemeFit sf;
  json scheme;
  try {
    sf = fit::fit_scheme(beds, fit_options_of(c));
    SchemeWriteInfo info;
    info.producer = "entrain-calibrate " + calibrate_version();
    info.date_utc = utc_now_iso8601();
    info.campaign_hash = store.hash();
    info.campaign_path = store.campaign_file().empty() ? f.campaign_path : store.campaign_file();
    scheme = scheme_json(sf, c, results, info);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: fit failed: %s\n", program.c_str(), e.what());
    if (f.report && !sf.materials.empty()) report_without_scheme(store, sf, program);
    return 1;
  }
  const std::string text = scheme.dump(2) + "\n";
  const std::string bad = validate_with_runtime(text);
  const std::string path = (fs::path(store.dir()) / "scheme.json").string();
  if (!bad.empty()) {
    write_file_atomic(path + ".rejected", text);
    std::fprintf(stderr, "%s: the fitted scheme is not accepted by libentrain (%s); written to %s.rejected for inspection\n",
                 program.c_str(), bad.c_str(), path.c_str());
    return 1;
  }
  write_file_atomic(path, text);
  std::fprintf(stderr, "%s: scheme written to %s (%zu cases%s)\n", program.c_str(), path.c_str(), results.size(),
               missing ? ", INCOMPLETE campaign" : "");
  for (const DomainText& t : scheme_domain_text(text))
    std::fprintf(stderr, "%s: calibrated domain of %s: %s\n", program.c_str(), t.material.c_str(), t.sentence().c_str());
  if (f.report) {
    try {
      const ReportSummary rs = write_report(store, sf, scheme, (fs::path(store.dir()) / "report").string());
      for (const auto& w : rs.warnings) std::fprintf(stderr, "%s: warning: %s\n", program.c_str(), w.c_str());
      std::fprintf(stderr, "%s: report written to %s (%zu figures, %zu CSV)\n", program.c_str(), rs.summary_path.c_str(),
                   rs.png_written, rs.csv_written);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: report failed: %s\n", program.c_str(), e.what());
      return 1;
    }
  }
  return 0;
}

Campaign campaign_from_args(const std::string& path, bool quick) {
  if (quick && !path.empty()) throw CampaignError("give either a campaign file or --quick, not both");
  if (quick) return parse_campaign(quick_campaign_json());
  // No file: README's main command runs the embedded quick campaign.
  if (path.empty()) return parse_campaign(quick_campaign_json());
  return load_campaign(path);
}

int default_threads(const MpiSession& mpi) {
  int hw = static_cast<int>(std::thread::hardware_concurrency());
  if (hw <= 0) hw = 1;
  int local = mpi.size();
  if (const char* l = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE")) local = std::max(1, std::atoi(l));
  return std::max(1, hw / std::max(1, local));
}

// The values of every subcommand's options (each subcommand sets those it has).
struct Options {
  std::string campaign_path, out_dir, shard_text, bed_cache, target_path;
  std::vector<std::string> merge_inputs;
  std::vector<double> reference_rates;
  bool quick = false, no_report = false, allow_incomplete = false;
  int threads = 0;
  int cores = 2;
  double progress_s = 5.0;
};

struct Subcommands {
  CLI::App *run, *merge, *fit, *report, *status, *estimate, *thresholds, *presets, *campaign;
};

Subcommands add_subcommands(CLI::App& app, Options& o) {
  Subcommands s{};
  s.run = app.add_subcommand("run", "run (or resume) a campaign; fits and reports when it is complete");
  s.run->add_option("campaign", o.campaign_path, "campaign JSON file (campaigns/*.json); none: the embedded quick campaign");
  s.run->add_flag("--quick", o.quick, "the embedded quick campaign (sand 200 um, a few minutes on 2 cores); the default");
  s.run->add_option("--out", o.out_dir, "result directory (default: calibration-<name>-<hash8>)");
  s.run->add_option("--threads", o.threads, "worker threads, one case each (default: cores / local MPI ranks)")->check(CLI::Range(1, 4096));
  s.run->add_option("--shard", o.shard_text, "run only shard i of N (0-based, e.g. 0/4); merge the shards later");
  s.run->add_option("--progress-interval", o.progress_s, "seconds between progress lines on stderr")->check(CLI::Range(0.05, 3600.0));
  s.run->add_flag("--no-report", o.no_report, "write the scheme but not the report");
  s.run->add_option("--bed-cache", o.bed_cache, "directory of reusable DEM beds (default: <out>/bed-cache; may be shared by campaigns)");

  s.merge = app.add_subcommand("merge", "combine shard result directories into one; fits and reports when complete");
  s.merge->add_option("--out", o.out_dir, "merged result directory")->required();
  s.merge->add_option("inputs", o.merge_inputs, "shard result directories")->required();
  s.merge->add_flag("--no-report", o.no_report, "write the scheme but not the report");

  s.fit = app.add_subcommand("fit", "fit the saved results and write <out>/scheme.json");
  s.fit->add_option("--out", o.out_dir, "result directory")->required();
  s.fit->add_flag("--allow-incomplete", o.allow_incomplete, "fit even if cases are missing (marked in the scheme)");
  s.fit->add_flag("--no-report", o.no_report, "do not write the report");

  s.report = app.add_subcommand("report", "figures (PNG + CSV) and the Markdown summary from the saved results");
  s.report->add_option("--out", o.out_dir, "result directory")->required();
  s.report->add_flag("--allow-incomplete", o.allow_incomplete, "report even if cases are missing");

  s.status = app.add_subcommand("status", "how many cases of a result directory are finished");
  s.status->add_option("--out", o.out_dir, "result directory")->required();

  s.estimate = app.add_subcommand("estimate", "project the wall time of a campaign from the measured cases of a sample run");
  s.estimate->add_option("--out", o.out_dir, "result directory of the sample run (same preset)")->required();
  s.estimate->add_option("--target", o.target_path, "the campaign to estimate (e.g. campaigns/jia-wang-table2.json)")->required();
  s.estimate->add_option("--cores", o.cores, "cores of the target machine")->check(CLI::Range(1, 1000000));

  s.thresholds = app.add_subcommand(
      "thresholds", "both threshold definitions per case as CSV: the first take-off within the window, the rate it reads, "
                    "and the u* at which the case's rate runs reach each reference rate");
  s.thresholds->add_option("--out", o.out_dir, "result directory")->required();
  s.thresholds->add_option("--rate", o.reference_rates,
                           "a further reference rate per m^2 s (repeatable)");

  s.presets = app.add_subcommand("presets", "print the accuracy presets (JSON: their knobs and what each is for)");
  s.campaign = app.add_subcommand("campaign", "print the embedded quick campaign (JSON)");
  return s;
}

int print_presets(const MpiSession& mpi) {
  json j = json::array();
  for (const auto& n : preset_names()) {
    json p = preset_to_json(preset_by_name(n));
    p["purpose"] = preset_by_name(n).purpose;
    j.push_back(p);
  }
  if (mpi.rank() == 0) std::cout << j.dump(2) << "\n";
  return 0;
}

int print_status(const std::string& out_dir) {
  const ResultStore s = ResultStore::open_existing(out_dir);
  std::vector<std::string> problems;
  const auto fin = s.finished(&problems);
  const auto all = enumerate_cases(s.campaign());
  std::cout << "campaign \"" << s.campaign().name << "\" (hash " << s.hash() << "): " << fin.size() << "/"
            << all.size() << " cases finished\n";
  for (const auto& p : problems) std::cout << "unreadable: " << p << "\n";
  return 0;
}

// The report from the saved results and the scheme already written (fitted first if none is).
int report_command(const std::string& out_dir, Finalize fin, const std::string& program) {
  const ResultStore s = ResultStore::open_existing(out_dir);
  const std::string sp = (fs::path(out_dir) / "scheme.json").string();
  if (!fs::exists(sp)) {
    fin.report = true;
    return finalize(s, fin, program);
  }
  std::vector<fit::BedRecord> beds;
  for (const auto& r : s.load_all()) beds.push_back(to_bed_record(r));
  const auto sf = fit::fit_scheme(beds, fit_options_of(s.campaign()));
  const ReportSummary rs = write_report(s, sf, json::parse(read_file(sp)), (fs::path(out_dir) / "report").string());
  for (const auto& w : rs.warnings) std::fprintf(stderr, "%s: warning: %s\n", program.c_str(), w.c_str());
  std::fprintf(stderr, "%s: report written to %s\n", program.c_str(), rs.summary_path.c_str());
  return 0;
}

// Copies the finished cases of the shard directories into one store, then fits it.
int merge_command(const Options& o, const Finalize& fin, const std::string& program) {
  std::vector<ResultStore> ins;
  for (const auto& d : o.merge_inputs) ins.push_back(ResultStore::open_existing(d));
  for (const auto& s : ins)
    if (s.hash() != ins.front().hash())
      throw StoreError("cannot merge \"" + s.dir() + "\" (campaign hash " + s.hash() + ") with \"" +
                       ins.front().dir() + "\" (hash " + ins.front().hash() + "): different campaigns");
  const ResultStore target =
      ResultStore::open_or_create(o.out_dir, ins.front().campaign(), ins.front().campaign_file());
  std::size_t copied = 0, present = 0;
  for (const auto& s : ins)
    for (const auto& id : s.finished()) {
      if (target.has(id)) {
        ++present;
        continue;
      }
      target.save(s.load(id));
      ++copied;
    }
  std::fprintf(stderr, "%s: merged %zu case results into %s (%zu already there)\n", program.c_str(), copied,
               o.out_dir.c_str(), present);
  return finalize(target, fin, program);
}

// Rank 0 creates the store; the others open it once it exists (shared file system). Every rank
// takes part in each collective, so a failing rank never leaves the others waiting. Null when
// any rank failed.
std::unique_ptr<ResultStore> open_store_on_every_rank(const MpiSession& mpi, const std::string& out_dir,
                                                      const Campaign& c, const std::string& campaign_file,
                                                      const std::string& who) {
  std::unique_ptr<ResultStore> store;
  auto open = [&]() -> long {
    try {
      store = std::make_unique<ResultStore>(ResultStore::open_or_create(out_dir, c, campaign_file));
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", who.c_str(), e.what());
      return 1;
    }
  };
  if (mpi.sum(mpi.rank() == 0 ? open() : 0) > 0) return nullptr;
  if (mpi.sum(mpi.rank() != 0 ? open() : 0) > 0) return nullptr;
  return store;
}

// Runs this process's cases of the campaign; rank 0 fits and reports once every case is in.
int run_command(Options o, Finalize fin, const MpiSession& mpi, const RunnerFactory& make_runner,
                const std::string& program) {
  const Campaign c = campaign_from_args(o.campaign_path, o.quick);
  fin.campaign_path = o.campaign_path;
  const Partition shard = o.shard_text.empty() ? Partition{} : parse_shard(o.shard_text);
  if (o.out_dir.empty()) o.out_dir = default_store_dir(c);
  std::string who = program;
  if (mpi.size() > 1) who += " rank " + std::to_string(mpi.rank()) + "/" + std::to_string(mpi.size());
  if (shard.count > 1) who += " shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count);
  const std::unique_ptr<ResultStore> store = open_store_on_every_rank(mpi, o.out_dir, c, o.campaign_path, who);
  if (!store) return 1;
  const auto all = enumerate_cases(c);
  const auto mine = select_cases(all, shard, Partition{mpi.rank(), mpi.size()});
  RunnerContext ctx{o.out_dir, o.bed_cache.empty() ? (fs::path(o.out_dir) / "bed-cache").string() : o.bed_cache};
  auto runner = make_runner(c, ctx);
  ExecOptions eo;
  eo.threads = o.threads > 0 ? o.threads : default_threads(mpi);
  eo.progress_interval_s = o.progress_s;
  eo.on_progress = [&](const ExecProgress& p) { print_progress(p, who); };
  std::fprintf(stderr, "[%s] campaign \"%s\" (hash %s, preset %s): %zu cases in all, %zu here, %d threads, runner %s, results in %s\n",
               who.c_str(), c.name.c_str(), store->hash().c_str(), c.accuracy.name.c_str(), all.size(), mine.size(),
               eo.threads, runner->name().c_str(), o.out_dir.c_str());
  const ExecSummary sum = execute(c, mine, *store, *runner, eo);
  for (const auto& e : sum.errors) std::fprintf(stderr, "[%s] case failed: %s\n", who.c_str(), e.c_str());
  std::fprintf(stderr, "[%s] %zu cases run, %zu resumed, %zu failed in %s\n", who.c_str(), sum.done,
               sum.already_done, sum.failed, duration_text(sum.wall_s).c_str());
  mpi.barrier();
  const long failed = mpi.sum(static_cast<long>(sum.failed));
  if (failed > 0) {
    if (mpi.rank() == 0)
      std::fprintf(stderr, "%s: %ld cases failed; fix the cause and rerun the same command to retry them "
                   "(finished cases are kept)\n", program.c_str(), failed);
    return 1;
  }
  if (mpi.rank() != 0) return 0;
  if (store->finished().size() < all.size()) {
    std::fprintf(stderr, "[%s] %zu of %zu cases of the campaign are in %s; run the other shards, then "
                 "`%s merge --out <dir> <shard dirs>`\n", who.c_str(), store->finished().size(), all.size(),
                 o.out_dir.c_str(), program.c_str());
    return 0;
  }
  return finalize(*store, fin, program);
}

// The parsed subcommand. Rank 0 alone prints and writes, except that `status` prints on every
// rank, `fit` opens the store on every rank, and in `run` every rank runs its share of the cases.
int dispatch(const Subcommands& cmd, const Options& o, const MpiSession& mpi, const RunnerFactory& make_runner,
             const std::string& program) {
  if (cmd.presets->parsed()) return print_presets(mpi);
  if (cmd.campaign->parsed()) {
    if (mpi.rank() == 0) std::cout << quick_campaign_json().dump(2) << "\n";
    return 0;
  }
  if (cmd.estimate->parsed()) {
    if (mpi.rank() != 0) return 0;
    return estimate_campaign(ResultStore::open_existing(o.out_dir), load_campaign(o.target_path), o.cores);
  }
  if (cmd.status->parsed()) return print_status(o.out_dir);
  if (cmd.thresholds->parsed()) {
    if (mpi.rank() != 0) return 0;
    const std::vector<double>& rates = o.reference_rates;
    std::cout << threshold_definitions_csv(threshold_definitions(ResultStore::open_existing(o.out_dir), rates), rates);
    return 0;
  }
  Finalize fin;
  fin.report = !o.no_report;
  fin.allow_incomplete = o.allow_incomplete;
  if (cmd.fit->parsed()) {
    const ResultStore s = ResultStore::open_existing(o.out_dir);
    return mpi.rank() == 0 ? finalize(s, fin, program) : 0;
  }
  if (cmd.report->parsed()) return mpi.rank() == 0 ? report_command(o.out_dir, fin, program) : 0;
  if (cmd.merge->parsed()) return mpi.rank() == 0 ? merge_command(o, fin, program) : 0;
  return run_command(o, fin, mpi, make_runner, program);
}

}  // namespace

int cli_main(int argc, char** argv, const RunnerFactory& make_runner, const std::string& program) {
  MpiSession mpi(argc, argv);
  CLI::App app{"entrain-calibrate: DEM entrainment campaigns -> fitted scheme with intervals, figures, report"};
  app.require_subcommand(1);
  Options o;
  const Subcommands cmd = add_subcommands(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (mpi.rank() == 0) return app.exit(e);
    return e.get_exit_code();
  }
  try {
    return dispatch(cmd, o, mpi, make_runner, program);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program.c_str(), e.what());
    return 1;
  }
}

}  // namespace entrain::cal
