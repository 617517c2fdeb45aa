#include "calibrate/core/cli.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>
#include <thread>

#include "calibrate/core/report.hpp"
#include "calibrate/core/scheme_writer.hpp"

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
    info.campaign_path = f.campaign_path;
    scheme = scheme_json(sf, c, results, info);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: fit failed: %s\n", program.c_str(), e.what());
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

// Cost model from measured cases: per (material, d) the bed build, and per (material, d,
// cohesion) the threshold search and the rate runs per u* level; a target case takes the
// nearest measured diameter of its material, its cost interpolated linearly in cohesion.
// Wall time on P cores: the beds are the scheduling units (a worker runs all cases of one
// bed), so the time is at least the total over P and at least the longest bed.
int estimate_campaign(const ResultStore& sample, const Campaign& target, int cores) {
  const auto results = sample.load_all();
  if (results.empty()) {
    std::fprintf(stderr, "estimate: no finished cases in \"%s\"\n", sample.dir().c_str());
    return 1;
  }
  std::printf("Projection from %zu measured cases in %s (preset %s). Per (material, d, cohesion), repeat 0:\n\n", results.size(),
              sample.dir().c_str(), sample.campaign().accuracy.name.c_str());
  if (preset_to_json(sample.campaign().accuracy) != preset_to_json(target.accuracy))
    std::fprintf(stderr, "estimate: warning: the sample ran preset %s, the target uses %s (with its overrides); "
                 "the projection assumes the sample's cost\n", sample.campaign().accuracy.name.c_str(), target.accuracy.name.c_str());
  struct Acc { double sum = 0; int n = 0; double mean() const { return n ? sum / n : 0.0; } };
  std::map<std::pair<std::string, double>, Acc> bed;
  std::map<std::tuple<std::string, double, double>, std::pair<Acc, Acc>> phase;  // threshold, rate per u*
  // CPU seconds where recorded (a loaded machine inflates wall time), else wall seconds.
  const bool cpu = std::all_of(results.begin(), results.end(), [](const CaseResult& r) { return r.cpu_s > 0.0; });
  for (const auto& r : results) {
    const double bs = cpu ? r.bed_cpu_s : r.bed_wall_s, ts = cpu ? r.threshold_cpu_s : r.threshold_wall_s,
                 rs = cpu ? r.rates_cpu_s : r.rates_wall_s;
    if (!r.bed_from_cache) { bed[{r.material, r.diameter_m}].sum += bs; bed[{r.material, r.diameter_m}].n++; }
    auto& ph = phase[{r.material, r.diameter_m, r.cohesion_G}];
    ph.first.sum += ts;
    ph.first.n++;
    if (!r.rates.empty()) { ph.second.sum += rs / r.rates.size(); ph.second.n++; }
  }
  std::printf("Cost measure: %s.\n\n", cpu ? "CPU seconds of each case's thread" : "wall seconds (no CPU times recorded)");
  auto nearest = [](double want, const std::vector<double>& have) {
    double best = have.front();
    for (double h : have) if (std::abs(std::log(std::max(h, 1e-9) / std::max(want, 1e-9))) < std::abs(std::log(std::max(best, 1e-9) / std::max(want, 1e-9)))) best = h;
    return best;
  };
  std::map<std::string, double> sample_density;
  for (const auto& r : results) sample_density[r.material] = r.density_kg_m3;
  const std::size_t nu = target.u_star.values.size();
  double total = 0, longest = 0;
  std::size_t ncases = 0;
  std::map<std::string, double> bed_cost;
  std::printf("| material | d (um) | cohesion (G) | sample used (material, d, G) | scale | bed build (s) | threshold (s) | rates (s, %zu u*) | case (s) |\n|---|---|---|---|---|---|---|---|---|\n", nu);
  for (const auto& c : enumerate_cases(target)) {
    // The sample of the same material, else the one of the nearest density.
    std::string mat = c.material.name;
    if (!sample_density.count(mat)) {
      double best = 1e300;
      for (const auto& [m, rho] : sample_density)
        if (std::abs(std::log(rho / c.material.density_kg_m3)) < best) {
          best = std::abs(std::log(rho / c.material.density_kg_m3));
          mat = m;
        }
    }
    std::vector<double> ds, cs;
    for (const auto& [k, a] : phase) if (std::get<0>(k) == mat) ds.push_back(std::get<1>(k));
    const double d = nearest(c.diameter_m, ds);
    for (const auto& [k, a] : phase) if (std::get<0>(k) == mat && std::get<1>(k) == d) cs.push_back(std::get<2>(k));
    // Cohesion: linear between the measured levels that bracket it (0 G is a level like any
    // other), the nearest level outside them.
    std::sort(cs.begin(), cs.end());
    const auto above = std::upper_bound(cs.begin(), cs.end(), c.cohesion_G);
    const double coh_lo = above == cs.begin() ? cs.front() : *(above - 1);
    const double coh_hi = above == cs.begin() || above == cs.end() ? coh_lo : *above;
    const double wt = coh_hi > coh_lo ? (c.cohesion_G - coh_lo) / (coh_hi - coh_lo) : 0.0;
    const auto& pl = phase[{mat, d, coh_lo}];
    const auto& ph_hi = phase[{mat, d, coh_hi}];
    const double thr_s = (1.0 - wt) * pl.first.mean() + wt * ph_hi.first.mean();
    const double rate_s = (1.0 - wt) * pl.second.mean() + wt * ph_hi.second.mean();
    char used[96];
    if (wt > 0.0) std::snprintf(used, sizeof used, "%g-%g", coh_lo, coh_hi);
    else std::snprintf(used, sizeof used, "%g", coh_lo);
    // Same box, grains and windows in seconds: the cost scales with the steps, 1/dt, and
    // dt ~ t_c = pi d sqrt(rho_p / (3 E)) (Eq. 4 with k_n = pi d E / 4).
    const double scale = (d / c.diameter_m) * std::sqrt(sample_density[mat] / c.material.density_kg_m3);
    const double b = (bed.count({mat, d}) ? bed[{mat, d}].mean() : 0.0) * scale;
    const bool first_of_bed = !bed_cost.count(c.bed_key);
    const double thr = thr_s * scale, rates = rate_s * nu * scale;
    const double cost = (first_of_bed ? b : 0.0) + thr + rates;
    bed_cost[c.bed_key] += cost;
    total += cost;
    ++ncases;
    if (c.repeat == 0)
      std::printf("| %s | %g | %g | %s, %g, %s | %.3f | %.1f | %.1f | %.1f | %.1f |\n", c.material.name.c_str(), c.diameter_m * 1e6,
                  c.cohesion_G, mat.c_str(), d * 1e6, used, scale, b, thr, rates, cost);
  }
  for (const auto& [k, v] : bed_cost) longest = std::max(longest, v);
  const double wall = std::max(total / cores, longest);
  std::printf("\ntarget \"%s\": %zu cases on %zu beds, %.0f core-s (%.2f core-h) in all; on %d cores about %.0f s (%.2f h); "
              "longest bed %.0f s.\n", target.name.c_str(), ncases, bed_cost.size(), total, total / 3600.0, cores, wall,
              wall / 3600.0, longest);
  return 0;
}

}  // namespace

int cli_main(int argc, char** argv, const RunnerFactory& make_runner, const std::string& program) {
  MpiSession mpi(argc, argv);
  CLI::App app{"entrain-calibrate: DEM entrainment campaigns -> fitted scheme with intervals, figures, report"};
  app.require_subcommand(1);

  std::string campaign_path, out_dir, shard_text;
  bool quick = false, no_report = false, allow_incomplete = false;
  int threads = 0;
  double progress_s = 5.0;

  auto* run = app.add_subcommand("run", "run (or resume) a campaign; fits and reports when it is complete");
  run->add_option("campaign", campaign_path, "campaign JSON file (campaigns/*.json); none: the embedded quick campaign");
  run->add_flag("--quick", quick, "the embedded quick campaign (sand 200 um, a few minutes on 2 cores); the default");
  run->add_option("--out", out_dir, "result directory (default: calibration-<name>-<hash8>)");
  run->add_option("--threads", threads, "worker threads, one case each (default: cores / local MPI ranks)")->check(CLI::Range(1, 4096));
  run->add_option("--shard", shard_text, "run only shard i of N (0-based, e.g. 0/4); merge the shards later");
  run->add_option("--progress-interval", progress_s, "seconds between progress lines on stderr")->check(CLI::Range(0.05, 3600.0));
  run->add_flag("--no-report", no_report, "write the scheme but not the report");
  std::string bed_cache;
  run->add_option("--bed-cache", bed_cache, "directory of reusable DEM beds (default: <out>/bed-cache; may be shared by campaigns)");

  std::vector<std::string> merge_inputs;
  auto* merge = app.add_subcommand("merge", "combine shard result directories into one; fits and reports when complete");
  merge->add_option("--out", out_dir, "merged result directory")->required();
  merge->add_option("inputs", merge_inputs, "shard result directories")->required();
  merge->add_flag("--no-report", no_report, "write the scheme but not the report");

  auto* fitc = app.add_subcommand("fit", "fit the saved results and write <out>/scheme.json");
  fitc->add_option("--out", out_dir, "result directory")->required();
  fitc->add_flag("--allow-incomplete", allow_incomplete, "fit even if cases are missing (marked in the scheme)");
  fitc->add_flag("--no-report", no_report, "do not write the report");

  auto* rep = app.add_subcommand("report", "figures (PNG + CSV) and the Markdown summary from the saved results");
  rep->add_option("--out", out_dir, "result directory")->required();
  rep->add_flag("--allow-incomplete", allow_incomplete, "report even if cases are missing");

  auto* status = app.add_subcommand("status", "how many cases of a result directory are finished");
  status->add_option("--out", out_dir, "result directory")->required();

  std::string target_path;
  int cores = 2;
  auto* estimate = app.add_subcommand("estimate", "project the wall time of a campaign from the measured cases of a sample run");
  estimate->add_option("--out", out_dir, "result directory of the sample run (same preset)")->required();
  estimate->add_option("--target", target_path, "the campaign to estimate (e.g. campaigns/jia-wang-table2.json)")->required();
  estimate->add_option("--cores", cores, "cores of the target machine")->check(CLI::Range(1, 1000000));

  auto* presets = app.add_subcommand("presets", "print the accuracy presets (JSON)");
  auto* camp = app.add_subcommand("campaign", "print the embedded quick campaign (JSON)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (mpi.rank() == 0) return app.exit(e);
    return e.get_exit_code();
  }

  try {
    if (presets->parsed()) {
      json j = json::array();
      for (const auto& n : preset_names()) j.push_back(preset_to_json(preset_by_name(n)));
      if (mpi.rank() == 0) std::cout << j.dump(2) << "\n";
      return 0;
    }
    if (camp->parsed()) {
      if (mpi.rank() == 0) std::cout << quick_campaign_json().dump(2) << "\n";
      return 0;
    }
    if (estimate->parsed()) {
      if (mpi.rank() != 0) return 0;
      return estimate_campaign(ResultStore::open_existing(out_dir), load_campaign(target_path), cores);
    }
    if (status->parsed()) {
      const ResultStore s = ResultStore::open_existing(out_dir);
      std::vector<std::string> problems;
      const auto fin = s.finished(&problems);
      const auto all = enumerate_cases(s.campaign());
      std::cout << "campaign \"" << s.campaign().name << "\" (hash " << s.hash() << "): " << fin.size() << "/"
                << all.size() << " cases finished\n";
      for (const auto& p : problems) std::cout << "unreadable: " << p << "\n";
      return 0;
    }
    Finalize fin;
    fin.report = !no_report;
    fin.allow_incomplete = allow_incomplete;
    if (fitc->parsed()) {
      const ResultStore s = ResultStore::open_existing(out_dir);
      return mpi.rank() == 0 ? finalize(s, fin, program) : 0;
    }
    if (rep->parsed()) {
      if (mpi.rank() != 0) return 0;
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
    if (merge->parsed()) {
      if (mpi.rank() != 0) return 0;
      std::vector<ResultStore> ins;
      for (const auto& d : merge_inputs) ins.push_back(ResultStore::open_existing(d));
      for (const auto& s : ins)
        if (s.hash() != ins.front().hash())
          throw StoreError("cannot merge \"" + s.dir() + "\" (campaign hash " + s.hash() + ") with \"" +
                           ins.front().dir() + "\" (hash " + ins.front().hash() + "): different campaigns");
      const ResultStore target = ResultStore::open_or_create(out_dir, ins.front().campaign());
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
                   out_dir.c_str(), present);
      return finalize(target, fin, program);
    }
    // run
    const Campaign c = campaign_from_args(campaign_path, quick);
    fin.campaign_path = campaign_path;
    const Partition shard = shard_text.empty() ? Partition{} : parse_shard(shard_text);
    if (out_dir.empty()) out_dir = default_store_dir(c);
    std::string who = program;
    if (mpi.size() > 1) who += " rank " + std::to_string(mpi.rank()) + "/" + std::to_string(mpi.size());
    if (shard.count > 1) who += " shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count);
    // Rank 0 creates the store; the others open it once it exists (shared file system).
    long open_failed = 0;
    std::unique_ptr<ResultStore> store;
    if (mpi.rank() == 0) {
      try {
        store = std::make_unique<ResultStore>(ResultStore::open_or_create(out_dir, c));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", who.c_str(), e.what());
        open_failed = 1;
      }
    }
    if (mpi.sum(open_failed) > 0) return 1;
    if (mpi.rank() != 0) {
      try {
        store = std::make_unique<ResultStore>(ResultStore::open_or_create(out_dir, c));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", who.c_str(), e.what());
        open_failed = 1;
      }
    }
    // Every rank takes part in each collective, so a failing rank never leaves the others waiting.
    if (mpi.sum(open_failed) > 0) return 1;
    const auto all = enumerate_cases(c);
    const auto mine = select_cases(all, shard, Partition{mpi.rank(), mpi.size()});
    RunnerContext ctx{out_dir, bed_cache.empty() ? (fs::path(out_dir) / "bed-cache").string() : bed_cache};
    auto runner = make_runner(c, ctx);
    ExecOptions eo;
    eo.threads = threads > 0 ? threads : default_threads(mpi);
    eo.progress_interval_s = progress_s;
    eo.on_progress = [&](const ExecProgress& p) { print_progress(p, who); };
    std::fprintf(stderr, "[%s] campaign \"%s\" (hash %s, preset %s): %zu cases in all, %zu here, %d threads, runner %s, results in %s\n",
                 who.c_str(), c.name.c_str(), store->hash().c_str(), c.accuracy.name.c_str(), all.size(), mine.size(),
                 eo.threads, runner->name().c_str(), out_dir.c_str());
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
                   out_dir.c_str(), program.c_str());
      return 0;
    }
    return finalize(*store, fin, program);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program.c_str(), e.what());
    return 1;
  }
}

}  // namespace entrain::cal
