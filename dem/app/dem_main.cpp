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

int run(int argc, char** argv) {
  CLI::App app{"entrain-dem: run a DEM scene (grains, box, contacts, bonds) and write VTK/CSV/JSON/state"};
  std::string scene_path, resume, out_dir;
  int threads = -1;
  long long steps_override = -1, timed_override = -1;
  bool quiet = false;
  app.add_option("scene", scene_path, "scene JSON file")->required();
  app.add_option("--resume", resume, "continue from this state file (scene gives outputs and duration)");
  app.add_option("--threads", threads, "OpenMP threads (overrides the scene)")->check(CLI::Range(0, 1024));
  app.add_option("--steps", steps_override, "total steps (overrides duration)")->check(CLI::Range(0LL, 1LL << 50));
  app.add_option("--timed-steps", timed_override, "time the last N steps separately (overrides duration.timed_steps)")
      ->check(CLI::Range(0LL, 1LL << 50));
  app.add_option("--out", out_dir, "output directory (overrides outputs.directory)");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  CLI11_PARSE(app, argc, argv);

  Scene scene = load_scene(scene_path);
  if (threads >= 0) scene.engine.threads = threads;
  if (!out_dir.empty()) scene.outputs.directory = out_dir;
  const Outputs& o = scene.outputs;
  fs::create_directories(o.directory);
  auto out_path = [&](const std::string& name) { return (fs::path(o.directory) / name).string(); };

  Engine eng = resume.empty() ? make_engine(scene) : Engine::load_state(resume);
  if (!resume.empty() && threads >= 0 && threads != eng.config().threads)
    std::cerr << "note: the state was written with " << eng.config().threads
              << " threads; bit-identical resumption needs the same count, keeping it\n";

  std::int64_t total = scene.duration.steps;
  if (scene.duration.time_s > 0.0) total = static_cast<std::int64_t>(std::ceil(scene.duration.time_s / eng.dt_s()));
  if (steps_override >= 0) total = steps_override;
  if (timed_override >= 0) scene.duration.timed_steps = timed_override;
  const std::int64_t timed = std::min<std::int64_t>(scene.duration.timed_steps, total);

  std::unique_ptr<SummaryCsv> csv;
  if (!o.summary_csv.empty()) csv = std::make_unique<SummaryCsv>(out_path(o.summary_csv));
  const VtkLines lines = o.vtk_lines == Outputs::Lines::contacts ? VtkLines::contacts
                         : o.vtk_lines == Outputs::Lines::bonds  ? VtkLines::bonds
                                                                 : VtkLines::none;
  const bool progress = o.progress && !quiet;
  if (progress)
    std::fprintf(stderr, "entrain-dem: %zu grains, dt = %.4g s (t_c = %.4g s), %lld steps\n", eng.size(),
                 eng.dt_s(), eng.contact_time_s(), static_cast<long long>(total));

  auto outputs_at = [&](std::int64_t s) {
    if (o.vtk_every_steps > 0 && s % o.vtk_every_steps == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "grains_%09lld.vtk", static_cast<long long>(s));
      write_vtk(eng, out_path(name), lines);
    }
    if (csv && o.summary_every_steps > 0 && s % o.summary_every_steps == 0) csv->add(summarize(eng));
    if (!o.state_file.empty() && o.state_every_steps > 0 && s > 0 && s % o.state_every_steps == 0)
      eng.save_state(out_path(o.state_file));
  };

  const auto t0 = Clock::now();
  auto last_report = t0;
  const std::int64_t start = eng.step_count();
  const std::int64_t end = start + total;
  Clock::time_point timed_t0;
  std::clock_t timed_c0 = 0;
  std::int64_t timed_start = end - timed;
  outputs_at(eng.step_count());
  while (eng.step_count() < end) {
    const std::int64_t s = eng.step_count();
    if (scene.bonds.enabled && s == scene.bonds.form_at_step && resume.empty()) {
      const std::size_t made = eng.form_bonds();
      if (progress) std::fprintf(stderr, "step %lld: formed %zu bonds\n", static_cast<long long>(s), made);
    }
    if (timed > 0 && s == timed_start) {
      timed_t0 = Clock::now();
      timed_c0 = std::clock();
    }
    eng.step();
    outputs_at(eng.step_count());
    if (progress && (eng.step_count() & 1023) == 0) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_report).count() > 2.0) {
        last_report = now;
        const double el = seconds_since(t0);
        const double done = static_cast<double>(eng.step_count() - start);
        const double rate = done / el;
        std::fprintf(stderr, "  %lld/%lld steps, %.0f steps/s, %.3g M particle-steps/s, ETA %.0f s\n",
                     static_cast<long long>(eng.step_count() - start), static_cast<long long>(total), rate,
                     rate * eng.size() * 1e-6, (total - done) / rate);
      }
    }
  }
  const double wall = seconds_since(t0);
  if (timed > 0) {
    const double tt = seconds_since(timed_t0);
    const double ct = static_cast<double>(std::clock() - timed_c0) / CLOCKS_PER_SEC;
    // Wall-clock throughput (what the peers print) and, for a loaded machine, the CPU time of
    // all threads of this process over the same phase.
    std::printf("timed phase: %lld steps with %zu grains in %.6g s = %.6g particle-steps/s\n",
                static_cast<long long>(timed), eng.size(), tt, static_cast<double>(timed) * eng.size() / tt);
    std::printf("timed phase cpu: %.6g s of CPU (all threads), %.1f%% of one core\n", ct, 100.0 * ct / tt);
  }
  const Summary sum = summarize(eng);
  if (csv && (o.summary_every_steps == 0 || eng.step_count() % o.summary_every_steps != 0)) csv->add(sum);
  if (!o.summary_json.empty()) {
    nlohmann::json j = to_json(sum);
    j["wall_s"] = wall;
    j["dt_s"] = eng.dt_s();
    j["contact_time_s"] = eng.contact_time_s();
    nlohmann::json bb = nlohmann::json::array();
    for (const BrokenBond& b : eng.broken_bonds())
      bb.push_back({{"id_a", b.id_a},
                    {"id_b", b.id_b},
                    {"position_m", {b.position_m.x, b.position_m.y, b.position_m.z}},
                    {"time_s", b.time_s},
                    {"step", b.step},
                    {"mode", b.mode == BondBreak::tension ? "tension" : b.mode == BondBreak::shear ? "shear" : "separation"},
                    {"force_N", b.force_N}});
    j["broken_bond_list"] = bb;
    std::ofstream f(out_path(o.summary_json));
    f << j.dump(2) << "\n";
    if (!f) throw RuntimeError("write failed: " + out_path(o.summary_json));
  }
  if (!o.state_file.empty()) eng.save_state(out_path(o.state_file));
  std::printf("done: %lld steps, t = %.6g s, %zu grains, KE = %.6g J, contacts = %zu, bonds = %zu, broken = %zu, %.3g s\n",
              static_cast<long long>(eng.step_count()), eng.time_s(), eng.size(), sum.kinetic_energy_J + sum.rotational_energy_J,
              sum.contacts, sum.bonds, sum.broken_bonds, wall);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "entrain-dem: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "entrain-dem: error: %s\n", e.what());
    return 1;
  }
}
