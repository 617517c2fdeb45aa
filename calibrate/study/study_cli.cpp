#include "calibrate/study/study_cli.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "calibrate/core/store.hpp"
#include "calibrate/study/study_report.hpp"

namespace entrain::cal::study {
namespace {

namespace fs = std::filesystem;

std::string hms(double s) {
  if (!(s >= 0.0) || !std::isfinite(s)) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

std::string gnuplot_program() {
  const char* g = std::getenv("ENTRAIN_GNUPLOT");
  return (g && *g) ? g : "gnuplot";
}

// Writes the tables and the plot script; runs gnuplot unless told not to. Returns 0 or 1.
int report(const StudyDefinition& d, const std::vector<ConfigResult>& results, const std::string& out_dir,
           bool plot, std::ostream& err) {
  const Comparison c = compare(d, results);
  const std::string gp = write_outputs(c, d, out_dir);
  err << "entrain-study: " << c.rows.size() << " configurations compared with \"" << c.reference << "\": "
      << (fs::path(out_dir) / "accuracy.csv").string() << ", " << (fs::path(out_dir) / "summary.md").string() << "\n";
  if (!plot) return 0;
  const std::string cmd = "cd '" + out_dir + "' && " + gnuplot_program() + " work-precision.gp > work-precision.gnuplot.log 2>&1";
  if (std::system(cmd.c_str()) != 0 || !fs::exists(fs::path(out_dir) / "work-precision.png")) {
    err << "entrain-study: gnuplot failed (see " << (fs::path(out_dir) / "work-precision.gnuplot.log").string()
        << "; install gnuplot-nox or set ENTRAIN_GNUPLOT); script left at " << gp << "\n";
    return 1;
  }
  err << "entrain-study: plot " << (fs::path(out_dir) / "work-precision.png").string() << "\n";
  return 0;
}

}  // namespace

int study_main(int argc, const char* const* argv, const RunnerFactory& make_runner, std::ostream& out,
               std::ostream& err) {
  CLI::App app{"entrain-study: what accuracy costs in time (issue 6, docs/accuracy.md)"};
  app.require_subcommand(1);
  StudyScale scale;
  scale.box_factor = 0.3;
  scale.window_factor = 0.5;
  scale.max_repeats = 2;
  std::string out_dir;
  std::vector<std::string> configs;
  int threads = 2, bootstrap = 400;
  double u_eval = 0.45, progress_s = 10.0;
  std::vector<double> u_factors{1.3, 2.0};
  bool no_plot = false;

  auto add_scale = [&](CLI::App* s) {
    s->add_option("--box-factor", scale.box_factor, "footprint scale of every preset, (0, 1] (default 0.3)")
        ->check(CLI::Range(1e-3, 1.0));
    s->add_option("--window-factor", scale.window_factor, "time-window scale of every preset, (0, 1] (default 0.5)")
        ->check(CLI::Range(1e-3, 1.0));
    s->add_option("--max-repeats", scale.max_repeats, "cap on every preset's repeats, 0 = none (default 2)")
        ->check(CLI::Range(0, 1000));
    s->add_option("--u-star-eval", u_eval, "u* in m/s where mu_u = a + b u* is compared, (0, 10] (default 0.45)")
        ->check(CLI::Range(1e-3, 10.0));
    s->add_option("--u-star-factors", u_factors, "comma-separated u* / u*t of the rate runs, each in (1, 100], at least 2 (default 1.3,2)")
        ->delimiter(',');
    s->add_option("--bootstrap", bootstrap, "bootstrap replicates of the noise estimates, [20, 100000] (default 400)")
        ->check(CLI::Range(20, 100000));
  };
  auto* run = app.add_subcommand("run", "run (or resume) the study, then write the tables and the plot");
  run->add_option("--out", out_dir, "study directory (results, runs, tables, plot)")->required();
  run->add_option("--configs", configs, "comma-separated configurations to run (default all; see list); the reference is always run")
      ->delimiter(',');
  run->add_option("--threads", threads, "worker threads, one case each, [1, 64] (default 2)")->check(CLI::Range(1, 64));
  run->add_option("--progress-interval", progress_s, "seconds between progress lines, [0.05, 3600] (default 10)")
      ->check(CLI::Range(0.05, 3600.0));
  run->add_flag("--no-plot", no_plot, "write the tables and the gnuplot script but do not run gnuplot");
  add_scale(run);
  auto* rep = app.add_subcommand("report", "tables and plot from the saved results of a study directory");
  rep->add_option("--out", out_dir, "study directory")->required();
  rep->add_flag("--no-plot", no_plot, "do not run gnuplot");
  auto* list = app.add_subcommand("list", "print the configurations (JSON) for the given scale");
  add_scale(list);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, out, err) == 0 ? 0 : 2;
  }

  StudyDefinition d;
  try {
    if (rep->parsed()) {
      const std::string sj = (fs::path(out_dir) / "study.json").string();
      if (!fs::exists(sj)) {
        err << "entrain-study: error: --out " << out_dir << " holds no study (no study.json)\n";
        return 2;
      }
      d = definition_from_json(nlohmann::json::parse(read_file(sj)));
      return report(d, load_finished(out_dir, d), out_dir, !no_plot, err);
    }
    d = default_definition(scale);
    d.case_spec.u_star_eval_m_s = u_eval;
    d.case_spec.u_star_factors = u_factors;
    d.bootstrap_replicates = bootstrap;
    if (!configs.empty()) d = select_configs(d, configs);
    validate_definition(d);
  } catch (const StudyError& e) {
    err << "entrain-study: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "entrain-study: error: " << e.what() << "\n";
    return 1;
  }
  if (list->parsed()) {
    out << definition_to_json(d).dump(2) << "\n";
    return 0;
  }

  StudyOptions o;
  o.threads = threads;
  o.progress_interval_s = progress_s;
  o.on_progress = [&err](const StudyProgress& p) {
    char head[160];
    std::snprintf(head, sizeof head, "[entrain-study] %zu/%zu configs (%zu resumed)", p.configs_done, p.configs_total,
                  p.configs_resumed);
    err << head;
    if (!p.current.empty()) {
      err << " | " << p.current << ": " << p.current_cases_done << "/" << p.current_cases_total << " cases";
      for (const std::string& r : p.running) err << ", " << r;
    } else if (!p.last_finished.empty()) {
      err << " | finished " << p.last_finished;
    }
    err << " | elapsed " << hms(p.elapsed_s) << " | ETA " << (p.eta_s >= 0.0 ? hms(p.eta_s) : std::string("?")) << "\n";
  };
  try {
    err << "entrain-study: " << d.configs.size() << " configurations, reference \"" << d.reference << "\", "
        << threads << " threads, results in " << out_dir << "\n";
    const std::vector<ConfigResult> res = run_study(d, out_dir, make_runner, o);
    return report(d, res, out_dir, !no_plot, err);
  } catch (const std::exception& e) {
    err << "entrain-study: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace entrain::cal::study
