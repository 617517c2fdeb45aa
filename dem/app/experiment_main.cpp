// entrain-experiment: the seed's entrainment experiment from a scene file
// (dem/experiment/case_json.hpp): build or load the cached bed, then the threshold search and/or
// rate runs at the listed u*. Writes results.json, events-u<u*>.csv and trajectories to the
// output directory.
//
//   entrain-experiment run scene.json [--out DIR] [--threads N] [--quiet]
//   entrain-experiment bed scene.json            # build/load the bed only, print its stats
//   entrain-experiment metrics DUMP --lx M --ly M --d M [--skip N]
//                         # porosity/coordination of a peer code's dump (id type x y z radius ...)
//
// Progress (done/total, rate, ETA) goes to stderr; a summary goes to stdout.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "dem/bed/bed_metrics.hpp"
#include "dem/core/error.hpp"
#include "dem/experiment/case_json.hpp"

using namespace entrain::dem;
using namespace entrain::dem::experiment;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Prints "stage: done/total (pct), rate /s, ETA" at most twice a second.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool on) : on_(on) {}
  ProgressFn fn() {
    if (!on_) return {};
    return [this](const Progress& p) {
      const auto now = Clock::now();
      if (p.stage != stage_) {
        stage_ = p.stage;
        t0_ = now;
        done0_ = p.done;
      }
      const bool last = p.total > 0 && p.done >= p.total;
      if (!last && std::chrono::duration<double>(now - last_).count() < 0.5) return;
      last_ = now;
      const double el = std::chrono::duration<double>(now - t0_).count();
      const double rate = el > 0 ? (p.done - done0_) / el : 0.0;
      const double eta = rate > 0 ? (p.total - p.done) / rate : 0.0;
      std::fprintf(stderr, "\r%s: %.4g/%.4g (%.0f%%), %.3g /s, ETA %.0f s   %s", p.stage.c_str(),
                   p.done, p.total, p.total > 0 ? 100.0 * p.done / p.total : 0.0, rate, eta,
                   last ? "\n" : "");
    };
  }

 private:
  bool on_;
  std::string stage_;
  Clock::time_point t0_ = Clock::now(), last_ = Clock::time_point{};
  double done0_ = 0.0;
};

// The bed's grains as a LIGGGHTS-style dump (id type x y z radius), for `metrics`.
void dump_bed(const PreparedBed& b, const std::string& path) {
  const Engine e = Engine::load_state(b.state_path);
  const ParticleStore& p = e.particles();
  std::ofstream f(path);
  if (!f) throw RuntimeError("cannot write " + path);
  f.precision(10);
  f << "ITEM: NUMBER OF ATOMS\n" << p.size() << "\nITEM: ATOMS id type x y z radius\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    f << p.id[i] << " 1 " << p.x[i] << ' ' << p.y[i] << ' ' << p.z[i] << ' ' << p.radius[i] << '\n';
}

void print_bed(const PreparedBed& b, double d) {
  const auto& s = b.stats;
  std::printf("bed %s (%s): %lld grains, trimmed %lld, H0 = %.3f d, surface before trim %.3f d, "
              "porosity p = %.4f, coordination %.3f, untrimmed p = %.4f Z = %.3f, "
              "H_bed = %.3f d, built in %.4g s simulated / %.1f s wall\n",
              b.key_hash.c_str(), b.from_cache ? "cache" : "built", (long long)s.grains,
              (long long)s.trimmed_total, s.h0_m / d, s.surface_first_calm_m / d, s.porosity,
              s.coordination, s.porosity_untrimmed, s.coordination_untrimmed, s.h_bed_m / d,
              s.simulated_time_s, s.wall_s);
}

int metrics(const std::string& path, double lx, double ly, double d, int skip, double gap_d,
            double slab_top_d) {
  std::ifstream f(path);
  if (!f) throw ConfigError("cannot read dump " + path);
  bed::Packing p;
  p.lx_m = lx;
  p.ly_m = ly;
  std::string line;
  // LAMMPS/LIGGGHTS "ITEM: ATOMS id type x y z radius ..." block, or plain rows after --skip.
  bool in_atoms = false;
  int skipped = 0;
  while (std::getline(f, line)) {
    if (line.rfind("ITEM:", 0) == 0) {
      in_atoms = line.rfind("ITEM: ATOMS", 0) == 0;
      continue;
    }
    if (!in_atoms && skipped++ < skip) continue;
    if (!in_atoms && skip < 0) continue;
    std::istringstream is(line);
    double id, type, x, y, z, r;
    if (!(is >> id >> type >> x >> y >> z >> r)) continue;
    p.x.push_back(x);
    p.y.push_back(y);
    p.z.push_back(z);
    p.r.push_back(r);
  }
  if (p.size() == 0) throw ConfigError("no grains read from " + path);
  const double surf = bed::surface_height(p, d);
  const double top = slab_top_d > 0.0 ? slab_top_d * d
                                      : std::max(3.0 * d, std::min(6.0 * d, surf - 2.0 * d));
  const double por = 1.0 - bed::solid_fraction(p, 2.0 * d, top);
  const double z = bed::mean_coordination(p, 2.0 * d, top, gap_d * d);
  std::printf("{\"grains\": %zu, \"surface_d\": %.4f, \"slab_d\": [2, %.3f], \"porosity\": %.5f, "
              "\"coordination\": %.4f, \"gap_d\": %g}\n",
              p.size(), surf / d, top / d, por, z, gap_d);
  return 0;
}

int run_scene(ExperimentScene x, bool quiet, bool bed_only, const std::string& dump) {
  ProgressPrinter pp(x.progress && !quiet);
  const double d = x.spec.diameter_m;
  const auto t0 = Clock::now();
  const PreparedBed b = prepare_bed(x.spec, x.cache_dir, pp.fn());
  print_bed(b, d);
  if (!dump.empty()) dump_bed(b, dump);
  if (bed_only) return 0;
  fs::create_directories(x.output_dir);
  nlohmann::json res = {{"bed", to_json(b.stats)}, {"bed_key", b.key_hash}};
  res["u_star_shao_lu_m_s"] = shao_lu_threshold_m_s(x.spec);
  res["relaxation_time_s"] = fluid::relaxation_time_s(x.spec.material.density_kg_m3, d, x.spec.air);
  if (x.threshold) {
    const ThresholdResult t = find_threshold(x.spec, b, x.search, pp.fn());
    std::printf("threshold u*t = %.4f m/s, bracket [%.4f, %.4f] (width %.4f), t_crit = %.4f s, "
                "window %.4g s, %zu probes, %.1f s wall\n",
                t.u_star_t_m_s, t.lower_m_s, t.upper_m_s, t.bracket_width_m_s, t.t_crit_s,
                t.window_s, t.probes.size(), t.cost.wall_s);
    res["threshold"] = to_json(t);
  }
  res["rate"] = nlohmann::json::array();
  for (double u : x.rate_u_star_m_s) {
    const RateResult r = measure_rate(x.spec, b, u, pp.fn());
    std::printf("rate at u* = %.4f m/s: %.5g +- %.3g grains/m^2/s (%lld in [%.4f, %.4f] s), "
                "%s (p = %.3f), t_crit = %.4f s, %.1f s wall%s\n",
                u, r.rate_per_m2_s, r.rate_uncertainty_per_m2_s, (long long)r.count_in_window,
                r.window_start_s, r.window_end_s, r.steady ? "steady" : "NOT steady",
                r.steadiness_p_value, r.t_crit_s, r.run.cost.wall_s,
                r.run.ended_eroded ? ", ended: the bed came down rate_max_erosion_d" : "");
    char name[64];
    std::snprintf(name, sizeof name, "events-u%.4f.csv", u);
    write_events_csv((fs::path(x.output_dir) / name).string(), r.run.events);
    res["rate"].push_back(to_json(r));
  }
  res["wall_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
  std::ofstream out(fs::path(x.output_dir) / "results.json");
  out << res.dump(2) << "\n";
  if (!out) throw RuntimeError("cannot write results.json in " + x.output_dir);
  return 0;
}

int main_impl(int argc, char** argv) {
  CLI::App app{"entrain-experiment: the seed's aerodynamic entrainment experiment"};
  app.require_subcommand(1);
  std::string scene, out, dump;
  int threads = -1;
  bool quiet = false;
  double lx = 0, ly = 0, d = 0;
  int skip = -1;
  double gap_d = 0.0, slab_top_d = 0.0;
  std::string bed_dump;
  auto* run = app.add_subcommand("run", "bed + threshold search and/or rate runs");
  run->add_option("scene", scene, "experiment scene JSON")->required();
  run->add_option("--out", out, "output directory (overrides outputs.directory)");
  run->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(0, 1024));
  run->add_flag("--quiet", quiet, "no progress on stderr");
  auto* bedc = app.add_subcommand("bed", "build or load the scene's bed and print its statistics");
  bedc->add_option("scene", scene, "experiment scene JSON")->required();
  bedc->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(0, 1024));
  bedc->add_flag("--quiet", quiet, "no progress on stderr");
  bedc->add_option("--dump", bed_dump, "write the bed as a dump (id type x y z radius)");
  auto* met = app.add_subcommand("metrics", "porosity and coordination of a peer code's dump");
  met->add_option("dump", dump, "LAMMPS/LIGGGHTS custom dump with id type x y z radius")->required();
  met->add_option("--lx", lx, "periodic length in x, m")->required()->check(CLI::PositiveNumber);
  met->add_option("--ly", ly, "periodic length in y, m")->required()->check(CLI::PositiveNumber);
  met->add_option("--d", d, "grain diameter, m")->required()->check(CLI::PositiveNumber);
  met->add_option("--skip", skip, "header lines to skip for a plain table");
  met->add_option("--gap-d", gap_d, "count pairs closer than this gap (in d) as contacts")
      ->check(CLI::Range(0.0, 1.0));
  met->add_option("--slab-top-d", slab_top_d, "top of the bulk slab [2 d, top] in d (0: auto)")
      ->check(CLI::Range(0.0, 1000.0));
  CLI11_PARSE(app, argc, argv);
  if (*met) return metrics(dump, lx, ly, d, skip, gap_d, slab_top_d);
  ExperimentScene x = load_experiment_scene(scene);
  if (threads >= 0) x.spec.threads = threads;
  if (!out.empty()) {
    x.output_dir = out;
    x.spec.trajectory_dir = out;
  }
  return run_scene(x, quiet, static_cast<bool>(*bedc), bed_dump);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return main_impl(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nentrain-experiment: error: %s\n", e.what());
    return 1;
  }
}
