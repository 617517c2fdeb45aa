// entrain-dem: run a DEM scene file (dem/scene/scene.hpp) and write its outputs.
//
//   entrain-dem scene.json [--resume state.bin] [--threads N] [--steps N] [--timed-steps N]
//               [--out DIR] [--quiet]
//
// Progress (steps done/total, rate, ETA) goes to stderr; the final summary line and, with
// duration.timed_steps, the timed phase's throughput go to stdout.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "dem/core/engine.hpp"
#include "dem/io/output.hpp"
#include "dem/scene/scene.hpp"

using namespace entrain::dem;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct CommandLine {
  std::string scene_path, resume, out_dir;
  int threads = -1;                                    ///< -1: the scene's
  long long steps_override = -1, timed_override = -1;  ///< -1: the scene's duration
  bool quiet = false;
};

/// Parses the command line; the exit code when the program stops here (help, bad arguments).
std::optional<int> parse_command_line(int argc, char** argv, CommandLine& cl) {
  CLI::App app{"entrain-dem: run a DEM scene (grains, box, contacts, bonds) and write VTK/CSV/JSON/state"};
  app.add_option("scene", cl.scene_path, "scene JSON file")->required();
  app.add_option("--resume", cl.resume, "continue from this state file (scene gives outputs and duration)");
  app.add_option("--threads", cl.threads, "OpenMP threads (overrides the scene)")->check(CLI::Range(0, 1024));
  app.add_option("--steps", cl.steps_override, "total steps (overrides duration)")->check(CLI::Range(0LL, 1LL << 50));
  app.add_option("--timed-steps", cl.timed_override, "time the last N steps separately (overrides duration.timed_steps)")
      ->check(CLI::Range(0LL, 1LL << 50));
  app.add_option("--out", cl.out_dir, "output directory (overrides outputs.directory)");
  app.add_flag("--quiet", cl.quiet, "no progress on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

/// The scene's engine, or the one a state file holds (the scene then gives outputs and duration).
Engine start_engine(const Scene& scene, const CommandLine& cl) {
  if (cl.resume.empty()) return make_engine(scene);
  Engine eng = Engine::load_state(cl.resume);
  if (cl.threads >= 0 && cl.threads != eng.config().threads)
    std::cerr << "note: the state was written with " << eng.config().threads
              << " threads; bit-identical resumption needs the same count, keeping it\n";
  return eng;
}

/// Steps to run: the scene's duration (time_s rounded up to whole steps) or --steps.
std::int64_t total_steps(const Scene& scene, const Engine& eng, const CommandLine& cl) {
  std::int64_t total = scene.duration.steps;
  if (scene.duration.time_s > 0.0) total = static_cast<std::int64_t>(std::ceil(scene.duration.time_s / eng.dt_s()));
  if (cl.steps_override >= 0) total = cl.steps_override;
  return total;
}

/// The files written during the run: VTK snapshots, summary CSV rows, periodic state files.
class PeriodicOutputs {
 public:
  explicit PeriodicOutputs(const Outputs& o) : o_(o) {
    if (!o.summary_csv.empty()) csv_ = std::make_unique<SummaryCsv>(path(o.summary_csv));
    lines_ = o.vtk_lines == Outputs::Lines::contacts ? VtkLines::contacts
             : o.vtk_lines == Outputs::Lines::bonds  ? VtkLines::bonds
                                                     : VtkLines::none;
  }

  std::string path(const std::string& name) const { return (fs::path(o_.directory) / name).string(); }

  /// What is due at step s.
  void at_step(Engine& eng, std::int64_t s) {
    if (o_.vtk_every_steps > 0 && s % o_.vtk_every_steps == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "grains_%09lld.vtk", static_cast<long long>(s));
      write_vtk(eng, path(name), lines_);
    }
    if (csv_ && o_.summary_every_steps > 0 && s % o_.summary_every_steps == 0) csv_->add(summarize(eng));
    if (!o_.state_file.empty() && o_.state_every_steps > 0 && s > 0 && s % o_.state_every_steps == 0)
      eng.save_state(path(o_.state_file));
  }

  /// The final summary row, unless the last step already wrote it.
  void final_row(const Engine& eng, const Summary& sum) {
    if (csv_ && (o_.summary_every_steps == 0 || eng.step_count() % o_.summary_every_steps != 0)) csv_->add(sum);
  }

 private:
  const Outputs& o_;
  std::unique_ptr<SummaryCsv> csv_;
  VtkLines lines_;
};

/// Steps done, rate and ETA on stderr, at most every 2 s.
class ProgressReport {
 public:
  ProgressReport(bool enabled, std::int64_t start, std::int64_t total, Clock::time_point t0)
      : enabled_(enabled), start_(start), total_(total), t0_(t0), last_(t0) {}

  void after_step(const Engine& eng) {
    if (!enabled_ || (eng.step_count() & 1023) != 0) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() <= 2.0) return;
    last_ = now;
    const double el = seconds_since(t0_);
    const double done = static_cast<double>(eng.step_count() - start_);
    const double rate = done / el;
    std::fprintf(stderr, "  %lld/%lld steps, %.0f steps/s, %.3g M particle-steps/s, ETA %.0f s\n",
                 static_cast<long long>(eng.step_count() - start_), static_cast<long long>(total_), rate,
                 rate * eng.size() * 1e-6, (total_ - done) / rate);
  }

 private:
  bool enabled_;
  std::int64_t start_, total_;
  Clock::time_point t0_, last_;
};

/// The last `steps` steps of the run, timed by wall clock and by CPU clock.
class TimedPhase {
 public:
  TimedPhase(std::int64_t steps, std::int64_t end) : steps_(steps), start_(end - steps) {}

  void before_step(std::int64_t s) {
    if (steps_ > 0 && s == start_) {
      t0_ = Clock::now();
      c0_ = std::clock();
    }
  }

  /// Wall-clock throughput (what the peers print) and, for a loaded machine, the CPU time of
  /// all threads of this process over the same phase.
  void print(std::size_t grains) const {
    if (steps_ <= 0) return;
    const double tt = seconds_since(t0_);
    const double ct = static_cast<double>(std::clock() - c0_) / CLOCKS_PER_SEC;
    std::printf("timed phase: %lld steps with %zu grains in %.6g s = %.6g particle-steps/s\n",
                static_cast<long long>(steps_), grains, tt, static_cast<double>(steps_) * grains / tt);
    std::printf("timed phase cpu: %.6g s of CPU (all threads), %.1f%% of one core\n", ct, 100.0 * ct / tt);
  }

 private:
  std::int64_t steps_, start_;
  Clock::time_point t0_;
  std::clock_t c0_ = 0;
};

/// The run's summary, time step and broken bonds as JSON.
void write_summary_json(const Engine& eng, const Summary& sum, double wall_s, const std::string& path) {
  nlohmann::json j = to_json(sum);
  j["wall_s"] = wall_s;
  j["dt_s"] = eng.dt_s();
  j["contact_time_s"] = eng.contact_time_s();
  nlohmann::json bb = nlohmann::json::array();
  for (const BrokenBond& b : eng.broken_bonds()) bb.push_back(to_json(b));
  j["broken_bond_list"] = bb;
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  if (!f) throw RuntimeError("write failed: " + path);
}

/// Steps the engine to `total` more steps, forming the scene's bonds at their step (not after a
/// resume), writing the periodic outputs. Returns the wall time of the loop.
double step_through(Engine& eng, const Scene& scene, const CommandLine& cl, std::int64_t total,
                    PeriodicOutputs& outputs, TimedPhase& timed, bool progress) {
  const auto t0 = Clock::now();
  const std::int64_t start = eng.step_count();
  const std::int64_t end = start + total;
  ProgressReport report(progress, start, total, t0);
  outputs.at_step(eng, eng.step_count());
  while (eng.step_count() < end) {
    const std::int64_t s = eng.step_count();
    if (scene.bonds.enabled && s == scene.bonds.form_at_step && cl.resume.empty()) {
      const std::size_t made = eng.form_bonds();
      if (progress) std::fprintf(stderr, "step %lld: formed %zu bonds\n", static_cast<long long>(s), made);
    }
    timed.before_step(s);
    eng.step();
    outputs.at_step(eng, eng.step_count());
    report.after_step(eng);
  }
  return seconds_since(t0);
}

int run(const CommandLine& cl) {
  Scene scene = load_scene(cl.scene_path);
  if (cl.threads >= 0) scene.engine.threads = cl.threads;
  if (!cl.out_dir.empty()) scene.outputs.directory = cl.out_dir;
  const Outputs& o = scene.outputs;
  fs::create_directories(o.directory);

  Engine eng = start_engine(scene, cl);
  const std::int64_t total = total_steps(scene, eng, cl);
  if (cl.timed_override >= 0) scene.duration.timed_steps = cl.timed_override;
  const std::int64_t timed_steps = std::min<std::int64_t>(scene.duration.timed_steps, total);

  PeriodicOutputs outputs(o);
  const bool progress = o.progress && !cl.quiet;
  if (progress)
    std::fprintf(stderr, "entrain-dem: %zu grains, dt = %.4g s (t_c = %.4g s), %lld steps\n", eng.size(),
                 eng.dt_s(), eng.contact_time_s(), static_cast<long long>(total));

  TimedPhase timed(timed_steps, eng.step_count() + total);
  const double wall = step_through(eng, scene, cl, total, outputs, timed, progress);
  timed.print(eng.size());
  const Summary sum = summarize(eng);
  outputs.final_row(eng, sum);
  if (!o.summary_json.empty()) write_summary_json(eng, sum, wall, outputs.path(o.summary_json));
  if (!o.state_file.empty()) eng.save_state(outputs.path(o.state_file));
  std::printf("done: %lld steps, t = %.6g s, %zu grains, KE = %.6g J, contacts = %zu, bonds = %zu, broken = %zu, %.3g s\n",
              static_cast<long long>(eng.step_count()), eng.time_s(), eng.size(), sum.kinetic_energy_J + sum.rotational_energy_J,
              sum.contacts, sum.bonds, sum.broken_bonds, wall);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CommandLine cl;
    if (const std::optional<int> code = parse_command_line(argc, argv, cl)) return *code;
    return run(cl);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "entrain-dem: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "entrain-dem: error: %s\n", e.what());
    return 1;
  }
}
