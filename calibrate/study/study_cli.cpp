#include "calibrate/study/study_cli.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "calibrate/core/report.hpp"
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

// The command line's values; the defaults are the study's scale of docs/accuracy.md.
struct StudyArgs {
  StudyScale scale{0.3, 0.5, 2};
  std::string out_dir;
  std::vector<std::string> configs;
  int threads = 2, bootstrap = 400;
  double u_eval = 0.45, progress_s = 10.0;
  std::vector<double> u_factors{1.3, 2.0};
  bool no_plot = false;
};

// The options that shape the definition (run and list take them).
void add_scale_options(CLI::App* s, StudyArgs& a) {
  s->add_option("--box-factor", a.scale.box_factor, "footprint scale of every preset, (0, 1] (default 0.3)")
      ->check(CLI::Range(1e-3, 1.0));
  s->add_option("--window-factor", a.scale.window_factor, "time-window scale of every preset, (0, 1] (default 0.5)")
      ->check(CLI::Range(1e-3, 1.0));
  s->add_option("--max-repeats", a.scale.max_repeats, "cap on every preset's repeats, 0 = none (default 2)")
      ->check(CLI::Range(0, 1000));
  s->add_option("--u-star-eval", a.u_eval, "u* in m/s where mu_u = a + b u* is compared, (0, 10] (default 0.45)")
      ->check(CLI::Range(1e-3, 10.0));
  s->add_option("--u-star-factors", a.u_factors, "comma-separated u* / u*t of the rate runs, each in (1, 100], at least 2 (default 1.3,2)")
      ->delimiter(',');
  s->add_option("--bootstrap", a.bootstrap, "bootstrap replicates of the noise estimates, [20, 100000] (default 400)")
      ->check(CLI::Range(20, 100000));
}

struct StudyCommands {
  CLI::App *run, *report, *list;
};

StudyCommands add_commands(CLI::App& app, StudyArgs& a) {
  StudyCommands c{};
  c.run = app.add_subcommand("run", "run (or resume) the study, then write the tables and the plot");
  c.run->add_option("--out", a.out_dir, "study directory (results, runs, tables, plot)")->required();
  c.run->add_option("--configs", a.configs, "comma-separated configurations to run (default all; see list); the reference is always run")
      ->delimiter(',');
  c.run->add_option("--threads", a.threads, "worker threads, one case each, [1, 64] (default 2)")->check(CLI::Range(1, 64));
  c.run->add_option("--progress-interval", a.progress_s, "seconds between progress lines, [0.05, 3600] (default 10)")
      ->check(CLI::Range(0.05, 3600.0));
  c.run->add_flag("--no-plot", a.no_plot, "write the tables and the gnuplot script but do not run gnuplot");
  add_scale_options(c.run, a);
  c.report = app.add_subcommand("report", "tables and plot from the saved results of a study directory");
  c.report->add_option("--out", a.out_dir, "study directory")->required();
  c.report->add_flag("--no-plot", a.no_plot, "do not run gnuplot");
  c.list = app.add_subcommand("list", "print the configurations (JSON) for the given scale");
  add_scale_options(c.list, a);
  return c;
}

// The definition the options give (run, list); StudyError for a bad value.
StudyDefinition definition_of(const StudyArgs& a) {
  StudyDefinition d = default_definition(a.scale);
  d.case_spec.u_star_eval_m_s = a.u_eval;
  d.case_spec.u_star_factors = a.u_factors;
  d.bootstrap_replicates = a.bootstrap;
  if (!a.configs.empty()) d = select_configs(d, a.configs);
  validate_definition(d);
  return d;
}

// `report`: the tables and plot of the study saved in --out.
int report_saved(const StudyArgs& a, std::ostream& err) {
  const std::string sj = (fs::path(a.out_dir) / "study.json").string();
  if (!fs::exists(sj)) {
    err << "entrain-study: error: --out " << a.out_dir << " holds no study (no study.json)\n";
    return 2;
  }
  const StudyDefinition d = definition_from_json(nlohmann::json::parse(read_file(sj)));
  return report(d, load_finished(a.out_dir, d), a.out_dir, !a.no_plot, err);
}

void print_progress(const StudyProgress& p, std::ostream& err) {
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
}

// `run`: the study, then its tables and plot.
int run_and_report(const StudyDefinition& d, const StudyArgs& a, const RunnerFactory& make_runner, std::ostream& err) {
  StudyOptions o;
  o.threads = a.threads;
  o.progress_interval_s = a.progress_s;
  o.on_progress = [&err](const StudyProgress& p) { print_progress(p, err); };
  try {
    err << "entrain-study: " << d.configs.size() << " configurations, reference \"" << d.reference << "\", "
        << a.threads << " threads, results in " << a.out_dir << "\n";
    const std::vector<ConfigResult> res = run_study(d, a.out_dir, make_runner, o);
    return report(d, res, a.out_dir, !a.no_plot, err);
  } catch (const std::exception& e) {
    err << "entrain-study: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int study_main(int argc, const char* const* argv, const RunnerFactory& make_runner, std::ostream& out,
               std::ostream& err) {
  CLI::App app{"entrain-study: what accuracy costs in time (docs/accuracy.md)"};
  app.require_subcommand(1);
  StudyArgs a;
  const StudyCommands cmd = add_commands(app, a);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, out, err) == 0 ? 0 : 2;
  }

  StudyDefinition d;
  try {
    if (cmd.report->parsed()) return report_saved(a, err);
    d = definition_of(a);
  } catch (const StudyError& e) {
    err << "entrain-study: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "entrain-study: error: " << e.what() << "\n";
    return 1;
  }
  if (cmd.list->parsed()) {
    out << definition_to_json(d).dump(2) << "\n";
    return 0;
  }
  return run_and_report(d, a, make_runner, err);
}

}  // namespace entrain::cal::study
