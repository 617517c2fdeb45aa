#include "calibrate/core/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "calibrate/fit/launch_fit.hpp"
#include "calibrate/fit/published_thresholds.hpp"
#include "calibrate/core/scheme_writer.hpp"
#include "calibrate/fit/stats.hpp"
#include "common/constants.hpp"
#include "entrain/entrain.h"

namespace entrain::cal {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using common::kPi;
constexpr double kDeg = common::kRadPerDegree;

std::string g(double v, int prec = 4) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

std::string quote(const std::string& s) { return "\"" + s + "\""; }

// The seed's Table 3 (and Sec. 3.2 for xi, Table 1 for A_N), for the comparison column.
struct SeedValues {
  double mean_a, mean_b, cv, alpha_median_deg, alpha_sigma_ln, beta_std_deg;
};
bool seed_values(const std::string& material, SeedValues& v) {
  if (material == "sand") v = {0.10, 0.62, 0.21, 15.0, 0.74, 5.9};
  else if (material == "snow") v = {0.13, 0.95, 0.21, 14.9, 0.63, 5.9};
  else return false;
  return true;
}

class Writer {
 public:
  explicit Writer(std::string dir) : dir_(std::move(dir)) {
    fs::create_directories(dir_);
    gnuplot_ = gnuplot_program();
    const std::string probe = gnuplot_ + " --version > /dev/null 2>&1";
    have_gnuplot_ = std::system(probe.c_str()) == 0;
    if (!have_gnuplot_)
      summary.warnings.push_back("gnuplot (\"" + gnuplot_ + "\") not found: CSV written, no PNG figures "
                                 "(install gnuplot-nox, or set ENTRAIN_GNUPLOT)");
  }
  std::string path(const std::string& name) const { return (fs::path(dir_) / name).string(); }
  void csv(const std::string& name, const std::string& header, const std::vector<std::string>& rows) {
    std::FILE* f = std::fopen(path(name).c_str(), "w");
    if (!f) throw std::runtime_error("cannot write \"" + path(name) + "\"");
    std::fprintf(f, "%s\n", header.c_str());
    for (const auto& r : rows) std::fprintf(f, "%s\n", r.c_str());
    std::fclose(f);
    ++summary.csv_written;
  }
  // body: gnuplot commands after the terminal and output are set.
  void plot(const std::string& base, const std::string& body) {
    summary.figures.push_back(base);
    const std::string gp = path(base + ".gp");
    std::FILE* f = std::fopen(gp.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write \"" + gp + "\"");
    std::fprintf(f, "set terminal pngcairo size 900,620 enhanced font 'sans,11'\nset output %s\n"
                    "set datafile separator ','\nset key outside right top\nset grid\n%s\n",
                 quote(path(base + ".png")).c_str(), body.c_str());
    std::fclose(f);
    if (!have_gnuplot_) return;
    const std::string cmd = gnuplot_ + " " + quote(gp) + " > " + quote(path(base + ".gnuplot.log")) + " 2>&1";
    if (std::system(cmd.c_str()) == 0 && fs::exists(path(base + ".png"))) {
      ++summary.png_written;
      fs::remove(path(base + ".gnuplot.log"));
    } else {
      summary.warnings.push_back("gnuplot failed on " + gp + " (see " + path(base + ".gnuplot.log") + ")");
    }
  }
  ReportSummary summary;

 private:
  std::string dir_;
  std::string gnuplot_;
  bool have_gnuplot_ = false;
};

std::string csvq(const std::string& s) { return s; }  // names are [a-z0-9_-]: no quoting needed

struct Group {
  std::vector<double> ut, tcrit;
  std::size_t beds = 0, no_threshold = 0;
};

// Histogram as a PDF over [lo, hi] with nb bins.
std::vector<std::pair<double, double>> histogram(const std::vector<double>& x, double lo, double hi, int nb) {
  std::vector<std::pair<double, double>> out;
  if (x.empty() || !(hi > lo)) return out;
  std::vector<double> c(nb, 0.0);
  const double w = (hi - lo) / nb;
  for (double v : x) {
    const int k = static_cast<int>(std::floor((v - lo) / w));
    if (k >= 0 && k < nb) c[k] += 1.0;
  }
  for (int k = 0; k < nb; ++k) out.push_back({lo + (k + 0.5) * w, c[k] / (static_cast<double>(x.size()) * w)});
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

double lognormal_pdf(double x, double median, double s) {
  if (!(x > 0.0)) return 0.0;
  const double z = std::log(x / median) / s;
  return std::exp(-0.5 * z * z) / (x * s * std::sqrt(2.0 * kPi));
}
double normal_pdf(double x, double m, double s) {
  const double z = (x - m) / s;
  return std::exp(-0.5 * z * z) / (s * std::sqrt(2.0 * kPi));
}

std::string est(const fit::Estimate& e, double scale = 1.0, int prec = 4) {
  std::string s = g(e.value * scale, prec);
  if (std::isfinite(e.ci.lo) && std::isfinite(e.ci.hi))
    s += " [" + g(std::min(e.ci.lo, e.ci.hi) * scale, prec) + ", " + g(std::max(e.ci.lo, e.ci.hi) * scale, prec) + "]";
  s += " (n = " + std::to_string(e.samples) + ")";
  return s;
}

// What the figures and the summary read: the campaign, its results and their fit, and the
// thresholds grouped per (material, d, cohesion).
struct ReportData {
  const Campaign& c;
  const std::vector<CaseResult>& results;
  const fit::SchemeFit& sf;
  double rho_f = 0.0, grav = 0.0;
  std::map<std::string, const fit::MaterialFit*> mf;
  std::map<std::string, double> density;
  std::map<std::tuple<std::string, double, double>, Group> groups;

  // The fitted A_N of a material; NaN when it has no fit.
  double an_fit(const std::string& m) const { return mf.count(m) ? mf.at(m)->A_N.value : NAN; }
};

ReportData report_data(const Campaign& c, const std::vector<CaseResult>& results, const fit::SchemeFit& sf) {
  ReportData r{c, results, sf, sf.options.rho_f_kg_m3, sf.options.g_m_s2, {}, {}, {}};
  for (const auto& m : sf.materials) r.mf[m.material] = &m;
  for (const auto& m : c.materials) r.density[m.name] = m.density_kg_m3;
  for (const auto& res : results) {
    Group& gr = r.groups[{res.material, res.diameter_m, res.cohesion_G}];
    ++gr.beds;
    if (res.threshold_found) {
      gr.ut.push_back(res.u_star_t_m_s);
      if (res.t_crit_s >= 0) gr.tcrit.push_back(res.t_crit_s);
    } else {
      ++gr.no_threshold;
    }
  }
  return r;
}

// The air of the published curves: the campaign's density and gravity, the DEM's viscosity.
ThresholdAir published_air(const ReportData& r) {
  ThresholdAir a;
  a.density_kg_m3 = r.rho_f;
  a.gravity_m_s2 = r.grav;
  return a;
}

// The published cohesionless curves (fit/published_thresholds.hpp) at one (material, d), as CSV
// cells.
std::string published_cells(double d, double density, const ThresholdAir& air) {
  std::string cells;
  for (const PublishedThreshold& c : published_thresholds())
    cells += "," + g(c.threshold_m_s(d, density, air), 6);
  return cells;
}

std::string published_header() {
  std::string h;
  for (const PublishedThreshold& c : published_thresholds()) h += "," + c.key;
  return h;
}

// Fig. 2 and 3 data: per (material, d, cohesion) the thresholds found, Shao and Lu's
// u*t = A_N x with the seed's and the fitted A_N, and the published cohesionless curves at d.
void write_threshold_csv(Writer& w, const ReportData& r) {
  const ThresholdAir air = published_air(r);
  std::vector<std::string> rows;
  for (const auto& [k, gr] : r.groups) {
    if (gr.ut.empty()) continue;
    const auto [mn, mx] = std::minmax_element(gr.ut.begin(), gr.ut.end());
    double mean = 0;
    for (double v : gr.ut) mean += v / gr.ut.size();
    const auto& [mat, d, coh] = k;
    const double x = fit::shao_lu_regressor(d, r.density.at(mat), coh, r.rho_f, r.grav);
    rows.push_back(csvq(mat) + "," + g(coh, 6) + "," + g(d * 1e6, 6) + "," + g(mean, 6) + "," + g(*mn, 6) + "," +
                   g(*mx, 6) + "," + std::to_string(gr.ut.size()) + "," + g(0.111 * x, 6) + "," + g(r.an_fit(mat) * x, 6) +
                   published_cells(d, r.density.at(mat), air));
  }
  const std::string header =
      "material,cohesion_G,diameter_um,u_star_t_mean_m_s,u_star_t_min_m_s,u_star_t_max_m_s,beds,shao_lu_seed_m_s,shao_lu_fitted_m_s" +
      published_header();
  w.csv("fig2_threshold_vs_diameter.csv", header, rows);
  w.csv("fig3_threshold_vs_cohesion.csv", header, rows);
}

// Fig. 2's published cohesionless curves over d, per material (columns 3, 4, 5 after d).
void write_published_curves(Writer& w, const ReportData& r) {
  const ThresholdAir air = published_air(r);
  std::vector<std::string> rows;
  for (const auto& m : r.c.materials)
    for (int i = 0; i <= 60; ++i) {
      const double d = 50e-6 * std::pow(1000e-6 / 50e-6, i / 60.0);
      rows.push_back(m.name + "," + g(d * 1e6, 6) + published_cells(d, m.density_kg_m3, air));
    }
  w.csv("fig2_published_curves.csv", "material,diameter_um" + published_header(), rows);
}

// Fig. 2's plot commands for the published curves: thin lines of the material's colour.
std::string published_curve_plots(Writer& w, const std::string& material, int lt) {
  std::string p;
  const std::string file = quote(w.path("fig2_published_curves.csv"));
  int col = 3, dash = 3;
  for (const PublishedThreshold& c : published_thresholds())
    p += ", " + file + " skip 1 using 2:(strcol(1) eq '" + material + "' ? $" + std::to_string(col++) +
         " : NaN) with lines lw 1 lt " + std::to_string(lt) + " dt " + std::to_string(dash++) + " title '" + c.label +
         " (" + material + ")'";
  return p;
}

// Shao and Lu curves, seed A_N and fitted A_N: over d (Fig. 2) and over cohesion (Fig. 3).
void write_shao_lu_curves(Writer& w, const ReportData& r) {
  const Campaign& c = r.c;
  std::vector<std::string> curve2, curve3;
  double cmax = 0;
  for (double coh : c.cohesions_G) cmax = std::max(cmax, coh);
  for (const auto& m : c.materials)
    for (double coh : c.cohesions_G)
      for (int i = 0; i <= 60; ++i) {
        const double d = 50e-6 * std::pow(1000e-6 / 50e-6, i / 60.0);
        const double x = fit::shao_lu_regressor(d, m.density_kg_m3, coh, r.rho_f, r.grav);
        curve2.push_back(m.name + "," + g(coh, 6) + "," + g(d * 1e6, 6) + "," + g(0.111 * x, 6) + "," + g(r.an_fit(m.name) * x, 6));
      }
  for (const auto& m : c.materials)
    for (double d : c.diameters_m)
      for (int i = 0; i <= 50; ++i) {
        const double coh = std::max(cmax, 1.0) * i / 50.0;
        const double x = fit::shao_lu_regressor(d, m.density_kg_m3, coh, r.rho_f, r.grav);
        curve3.push_back(m.name + "," + g(coh, 6) + "," + g(d * 1e6, 6) + "," + g(0.111 * x, 6) + "," + g(r.an_fit(m.name) * x, 6));
      }
  w.csv("fig2_shao_lu_curves.csv", "material,cohesion_G,diameter_um,shao_lu_seed_m_s,shao_lu_fitted_m_s", curve2);
  w.csv("fig3_shao_lu_curves.csv", "material,cohesion_G,diameter_um,shao_lu_seed_m_s,shao_lu_fitted_m_s", curve3);
}

void plot_thresholds(Writer& w, const Campaign& c) {
  std::string p2 = "set title 'u*_t vs d (Fig. 2): runs (mean, min-max); Eq. 12, fitted A_N (solid), A_N = 0.111 (dashed); published curves (thin)'\nset xrange [40:1100]\n"
                   "set xlabel 'd (um)'\nset ylabel 'u*_t (m/s)'\nset logscale xy\nset key inside left top font ',8'\nplot ";
  std::string p3 = "set title 'u*_t vs cohesion (Fig. 3): runs (mean, min-max); Shao and Lu, fitted A_N (solid), A_N = 0.111 (dashed)'\nset xlabel 'F_{/Symbol F} (G)'\nset ylabel 'u*_t (m/s)'\nplot ";
  int lt = 1;
  bool first2 = true, first3 = true;
  for (const auto& m : c.materials)
    for (double coh : c.cohesions_G) {
      const std::string sel = "(strcol(1) eq '" + m.name + "' && abs($2 - " + g(coh, 8) + ") < 1e-9 ? ";
      p2 += std::string(first2 ? "" : ", ") + quote(w.path("fig2_threshold_vs_diameter.csv")) + " skip 1 using 3:" + sel +
            "$4 : NaN):5:6 with yerrorbars lt " + std::to_string(lt) + " pt 7 title '" + m.name + " " + g(coh) + " G', " +
            quote(w.path("fig2_shao_lu_curves.csv")) + " skip 1 using 3:" + sel + "$5 : NaN) with lines lt " +
            std::to_string(lt) + " notitle, " + quote(w.path("fig2_shao_lu_curves.csv")) + " skip 1 using 3:" + sel +
            "$4 : NaN) with lines lt " + std::to_string(lt) + " dt 2 notitle";
      first2 = false;
      ++lt;
    }
  lt = 1;
  for (const auto& m : c.materials) {
    p2 += published_curve_plots(w, m.name, lt);
    lt += static_cast<int>(c.cohesions_G.size());
  }
  lt = 1;
  for (const auto& m : c.materials)
    for (double d : c.diameters_m) {
      const std::string sel = "(strcol(1) eq '" + m.name + "' && abs($3 - " + g(d * 1e6, 8) + ") < 1e-6 ? ";
      p3 += std::string(first3 ? "" : ", ") + quote(w.path("fig3_threshold_vs_cohesion.csv")) + " skip 1 using 2:" + sel +
            "$4 : NaN):5:6 with yerrorbars lt " + std::to_string(lt) + " pt 7 title '" + m.name + " " + g(d * 1e6) + " um', " +
            quote(w.path("fig3_shao_lu_curves.csv")) + " skip 1 using 2:" + sel + "$5 : NaN) with lines lt " +
            std::to_string(lt) + " notitle, " + quote(w.path("fig3_shao_lu_curves.csv")) + " skip 1 using 2:" + sel +
            "$4 : NaN) with lines lt " + std::to_string(lt) + " dt 2 notitle";
      first3 = false;
      ++lt;
    }
  w.plot("fig2_threshold_vs_diameter", p2);
  w.plot("fig3_threshold_vs_cohesion", p3);
}

// Fig. 4: response time vs u*.
void figure_response_time(Writer& w, const ReportData& r) {
  std::vector<std::string> rows;
  for (const auto& res : r.results)
    for (const auto& q : res.rates)
      if (q.t_first_s >= 0)
        rows.push_back(res.material + "," + g(res.diameter_m * 1e6, 6) + "," + g(res.cohesion_G, 6) + "," +
                       std::to_string(res.repeat) + "," + g(q.u_star_m_s, 6) + "," + g(q.t_first_s, 6));
  w.csv("fig4_tcrit_vs_ustar.csv", "material,diameter_um,cohesion_G,repeat,u_star_m_s,t_crit_s", rows);
  std::string p = "set title 'Response time t_{crit} (first take-off) vs u* (Fig. 4)'\nset xlabel 'u* (m/s)'\n"
                  "set ylabel 't_{crit} (s)'\nset logscale y\nplot ";
  bool first = true;
  int lt = 1;
  for (const auto& m : r.c.materials)
    for (double coh : r.c.cohesions_G) {
      p += std::string(first ? "" : ", ") + quote(w.path("fig4_tcrit_vs_ustar.csv")) + " skip 1 using 5:(strcol(1) eq '" +
           m.name + "' && abs($3 - " + g(coh, 8) + ") < 1e-9 ? $6 : NaN) with points lt " + std::to_string(lt++) +
           " pt 7 title '" + m.name + " " + g(coh) + " G'";
      first = false;
    }
  w.plot("fig4_tcrit_vs_ustar", p);
}

// Fig. 6 data: every rate run, and Eq. 13 with the fitted xi and each group's mean u*t.
void write_rate_csv(Writer& w, const ReportData& r) {
  std::vector<std::string> rows, curve;
  for (const auto& res : r.results)
    for (const auto& q : res.rates)
      rows.push_back(res.material + "," + g(res.diameter_m * 1e6, 6) + "," + g(res.cohesion_G, 6) + "," + std::to_string(res.repeat) +
                     "," + g(q.u_star_m_s, 6) + "," + g(q.rate_per_m2_s, 6) + "," + g(q.rate_sigma_per_m2_s, 6) + "," +
                     std::to_string(q.count_in_window) + "," + (q.steady ? "1" : "0") + "," +
                     (q.ended_eroded ? "1" : "0") + "," + g(q.window_end_s - q.window_start_s, 6));
  for (const auto& [k, gr] : r.groups) {
    if (gr.ut.empty()) continue;
    const auto& [mat, d, coh] = k;
    double ut = 0, umax = 0;
    for (double v : gr.ut) ut += v / gr.ut.size();
    for (const auto& res : r.results)
      if (res.material == mat && res.diameter_m == d && res.cohesion_G == coh)
        for (const auto& q : res.rates) umax = std::max(umax, q.u_star_m_s);
    const double xi = r.mf.count(mat) ? r.mf.at(mat)->xi.value : NAN;
    for (int i = 0; i <= 40; ++i) {
      const double u = ut + (std::max(umax * 1.1, ut * 1.01) - ut) * i / 40.0;
      const double ne = xi * u * (1.0 - ut * ut / (u * u)) / std::pow(d, 3);
      curve.push_back(mat + "," + g(d * 1e6, 6) + "," + g(coh, 6) + "," + g(u, 6) + "," + g(ne, 6));
    }
  }
  w.csv("fig6_rate_vs_ustar.csv", "material,diameter_um,cohesion_G,repeat,u_star_m_s,rate_per_m2_s,rate_sigma_per_m2_s,count_in_window,steady,ended_eroded,window_s", rows);
  w.csv("fig6_eq13_curves.csv", "material,diameter_um,cohesion_G,u_star_m_s,rate_eq13_per_m2_s", curve);
}

// Fig. 6: rate vs u* with Eq. 13.
void figure_rate(Writer& w, const ReportData& r) {
  write_rate_csv(w, r);
  std::string p = "set title 'Entrainment rate vs u* (Fig. 6); lines: Eq. 13 with the fitted xi and the mean u*_t'\n"
                  "set xlabel 'u* (m/s)'\nset ylabel 'N_e (m^{-2} s^{-1})'\nplot ";
  bool first = true;
  int lt = 1;
  for (const auto& [k, gr] : r.groups) {
    const auto& [mat, d, coh] = k;
    const std::string sel = "(strcol(1) eq '" + mat + "' && abs($2 - " + g(d * 1e6, 8) + ") < 1e-6 && abs($3 - " + g(coh, 8) + ") < 1e-9 ? ";
    p += std::string(first ? "" : ", ") + quote(w.path("fig6_rate_vs_ustar.csv")) + " skip 1 using 5:" + sel +
         "$6 : NaN):7 with yerrorbars lt " + std::to_string(lt) + " pt 7 title '" + mat + " " + g(d * 1e6) + " um " + g(coh) +
         " G', " + quote(w.path("fig6_eq13_curves.csv")) + " skip 1 using 4:" + sel + "$5 : NaN) with lines lt " +
         std::to_string(lt) + " notitle";
    first = false;
    ++lt;
  }
  w.plot("fig6_rate_vs_ustar", p);
}

// Fig. 7 data: the speed PDF normalised by the fitted median at its u*, the speed groups, and
// the fitted lines.
void write_speed_csv(Writer& w, const ReportData& r) {
  std::vector<std::string> rows, groups_rows, curve;
  for (const auto& m : r.sf.materials) {
    const double a = m.speed_median_a.value, b = m.speed_median_b.value, s = m.speed_sigma_ln.value;
    std::vector<double> norm;
    for (const auto& res : r.results)
      if (res.material == m.material)
        for (const auto& q : res.rates) {
          const double med = a + b * q.u_star_m_s;
          if (!(med > 0)) continue;
          for (const auto& t : q.takeoffs)
            if (t.speed_m_s > 0) norm.push_back(t.speed_m_s / med);
        }
    const double hi = std::max(quantile(norm, 0.995), 1.5);
    for (const auto& [x, pdf] : histogram(norm, 0.0, hi, 30))
      rows.push_back(m.material + "," + g(x, 6) + "," + g(pdf, 6) + "," + g(lognormal_pdf(x, 1.0, s), 6));
    double umax = 0;
    for (const auto& sg : m.speed_groups) {
      groups_rows.push_back(m.material + "," + g(sg.diameter_m * 1e6, 6) + "," + g(sg.cohesion_G, 6) + "," +
                            g(sg.u_star_m_s, 6) + "," + g(sg.fit.mean, 6) + "," + g(sg.fit.median, 6) + "," +
                            g(sg.fit.sigma_ln, 6) + "," + std::to_string(sg.fit.n) + "," +
                            g(std::sqrt(2.0 * r.grav * sg.diameter_m), 6));
      umax = std::max(umax, sg.u_star_m_s);
    }
    for (int i = 0; i <= 40; ++i) {
      const double u = umax * 1.15 * i / 40.0;
      curve.push_back(m.material + "," + g(u, 6) + "," + g((a + b * u) * std::exp(0.5 * s * s), 6) + "," + g(a + b * u, 6));
    }
  }
  w.csv("fig7a_speed_pdf.csv", "material,speed_over_median,pdf,fitted_lognormal_pdf", rows);
  w.csv("fig7b_speed_vs_ustar.csv", "material,diameter_um,cohesion_G,u_star_m_s,mean_speed_m_s,median_speed_m_s,sigma_ln,n,sqrt_2gd_m_s", groups_rows);
  w.csv("fig7b_fitted_lines.csv", "material,u_star_m_s,fitted_mean_m_s,fitted_median_m_s", curve);
}

// The plot of one material's histogram (column 3, boxes) and its fitted PDF (column 4).
std::string histogram_and_fit(const std::string& file, const std::string& sel, int lt, const std::string& material,
                              const std::string& fit_title) {
  return quote(file) + " skip 1 using 2:" + sel + "$3 : NaN) with boxes lt " + std::to_string(lt) + " title '" +
         material + " runs', " + quote(file) + " skip 1 using 2:" + sel + "$4 : NaN) with lines lw 2 lt " +
         std::to_string(lt) + " title '" + material + " " + fit_title + "'";
}

// Fig. 7: take-off speed PDF and mean vs u*.
void figure_speed(Writer& w, const ReportData& r) {
  write_speed_csv(w, r);
  std::string pa = "set title 'Take-off speed PDF, speed / fitted median at its u* (Fig. 7a)'\nset xlabel '|V| / median(u*)'\n"
                   "set ylabel 'PDF'\nset style fill transparent solid 0.35\nplot ";
  std::string pb = "set title 'Mean take-off speed vs u* (Fig. 7b); lines: fit; dashed: sqrt(2 g d)'\nset xlabel 'u* (m/s)'\n"
                   "set ylabel 'mean |V| (m/s)'\nplot ";
  bool first = true;
  int lt = 1;
  for (const auto& m : r.sf.materials) {
    const std::string sel = "(strcol(1) eq '" + m.material + "' ? ";
    pa += std::string(first ? "" : ", ") + histogram_and_fit(w.path("fig7a_speed_pdf.csv"), sel, lt, m.material, "lognormal fit");
    pb += std::string(first ? "" : ", ") + quote(w.path("fig7b_speed_vs_ustar.csv")) + " skip 1 using 4:" + sel +
          "$5 : NaN) with points pt 7 lt " + std::to_string(lt) + " title '" + m.material + " groups', " +
          quote(w.path("fig7b_fitted_lines.csv")) + " skip 1 using 2:" + sel + "$3 : NaN) with lines lw 2 lt " +
          std::to_string(lt) + " title '" + m.material + " fitted mean', " + quote(w.path("fig7b_speed_vs_ustar.csv")) +
          " skip 1 using 4:" + sel + "$9 : NaN) with linespoints dt 2 lt " + std::to_string(lt) + " title 'sqrt(2gd)'";
    first = false;
    ++lt;
  }
  w.plot("fig7a_speed_pdf", pa);
  w.plot("fig7b_speed_vs_ustar", pb);
}

// Fig. 8 data: alpha and beta histograms beside the fitted lognormal and normal PDFs.
void write_angle_csv(Writer& w, const ReportData& r) {
  std::vector<std::string> ra, rb;
  for (const auto& m : r.sf.materials) {
    std::vector<double> al, be;
    for (const auto& res : r.results)
      if (res.material == m.material)
        for (const auto& q : res.rates)
          for (const auto& t : q.takeoffs) {
            if (t.alpha_deg > 0) al.push_back(t.alpha_deg);
            be.push_back(t.beta_deg);
          }
    const double amed = m.alpha_median_rad.value / kDeg, as = m.alpha_sigma_ln.value;
    for (const auto& [x, pdf] : histogram(al, 0.0, std::min(180.0, std::max(quantile(al, 0.99), 1.0)), 30))
      ra.push_back(m.material + "," + g(x, 6) + "," + g(pdf, 6) + "," + g(lognormal_pdf(x, amed, as), 6));
    const double bm = m.beta_mean_rad.value / kDeg, bs = m.beta_std_rad.value / kDeg;
    const double lim = std::max({std::abs(quantile(be, 0.005)), std::abs(quantile(be, 0.995)), 1.0});
    for (const auto& [x, pdf] : histogram(be, -lim, lim, 30))
      rb.push_back(m.material + "," + g(x, 6) + "," + g(pdf, 6) + "," + g(normal_pdf(x, bm, bs), 6));
  }
  w.csv("fig8a_alpha_pdf.csv", "material,alpha_deg,pdf,fitted_lognormal_pdf", ra);
  w.csv("fig8b_beta_pdf.csv", "material,beta_deg,pdf,fitted_normal_pdf", rb);
}

// Fig. 8: alpha and beta PDFs.
void figure_angles(Writer& w, const ReportData& r) {
  write_angle_csv(w, r);
  std::string pa = "set title 'Take-off angle alpha = atan(w/u) PDF (Fig. 8a)'\nset xlabel 'alpha (deg)'\nset ylabel 'PDF (1/deg)'\n"
                   "set style fill transparent solid 0.35\nplot ";
  std::string pb = "set title 'Lateral angle beta = atan(v/u) PDF (Fig. 8b)'\nset xlabel 'beta (deg)'\nset ylabel 'PDF (1/deg)'\n"
                   "set style fill transparent solid 0.35\nplot ";
  bool first = true;
  int lt = 1;
  for (const auto& m : r.sf.materials) {
    const std::string sel = "(strcol(1) eq '" + m.material + "' ? ";
    for (auto* pp : {&pa, &pb}) {
      const std::string file = pp == &pa ? w.path("fig8a_alpha_pdf.csv") : w.path("fig8b_beta_pdf.csv");
      *pp += std::string(first ? "" : ", ") + histogram_and_fit(file, sel, lt, m.material, "fit");
    }
    first = false;
    ++lt;
  }
  w.plot("fig8a_alpha_pdf", pa);
  w.plot("fig8b_beta_pdf", pb);
}

// The summary's Table 3 for one material: fitted values beside the seed's.
void summary_table3(std::ostringstream& md, const fit::MaterialFit& m) {
  SeedValues sv{};
  const bool has_seed = seed_values(m.material, sv);
  const double s = m.speed_sigma_ln.value;
  md << "## Table 3: " << m.material << " (" << m.beds << " case results on " << m.physical_beds << " beds)\n\n";
  md << "| Item | Function | Fitted here: value [95% interval] (n) | Seed (Table 3) |\n|---|---|---|---|\n";
  md << "| u*t | Eq. 12, A_N (sqrt form) | " << est(m.A_N) << " | 0.111 |\n";
  md << "| N_e | Eq. 13, xi | " << est(m.xi) << " | ~1e-2 (Sec. 3.2: ten times 1e-3; not printed) |\n";
  md << "| CV | lognormal, median = a + b u* | a = " << est(m.speed_median_a) << " m/s, b = " << est(m.speed_median_b)
     << " | (mean form below) |\n";
  md << "| CV | sigma_ln | " << est(m.speed_sigma_ln) << "; KS p = " << g(m.speed_sigma_ln.ks_p, 3) << " | "
     << (has_seed ? g(std::sqrt(std::log(1 + sv.cv * sv.cv)), 4) + " (from std = 0.21 mean)" : "-") << " |\n";
  md << "| CV | mean = a' + b' u* (group means fitted directly) | a' = " << est(m.speed_mean_a) << " m/s, b' = "
     << est(m.speed_mean_b) << " | " << (has_seed ? "a' = " + g(sv.mean_a) + ", b' = " + g(sv.mean_b) : "-") << " |\n";
  md << "| CV | std/mean (regression of group std on group mean) | " << est(m.speed_cv) << "; lognormal sqrt(exp(s^2)-1) = "
     << g(std::sqrt(std::expm1(s * s)), 4) << " | " << (has_seed ? g(sv.cv) : "-") << " |\n";
  md << "| alpha | lognormal, median (deg) | " << est(m.alpha_median_rad, 1.0 / kDeg) << "; KS p = "
     << g(m.alpha_median_rad.ks_p, 3) << " | " << (has_seed ? g(sv.alpha_median_deg) : "-") << " |\n";
  md << "| alpha | sigma_ln | " << est(m.alpha_sigma_ln) << " | " << (has_seed ? g(sv.alpha_sigma_ln) : "-") << " |\n";
  md << "| beta | normal, mean (deg) | " << est(m.beta_mean_rad, 1.0 / kDeg) << "; KS p = " << g(m.beta_std_rad.ks_p, 3)
     << " | 0 |\n";
  md << "| beta | std (deg) | " << est(m.beta_std_rad, 1.0 / kDeg) << " | " << (has_seed ? g(sv.beta_std_deg) : "-") << " |\n\n";
  if (m.beds_without_threshold > 0)
    md << m.beds_without_threshold << " case(s) found no threshold within the search and are left out of A_N and xi.\n\n";
}

// The summary's threshold table (Fig. 2-3 in numbers).
void summary_thresholds(std::ostringstream& md, const ReportData& r) {
  md << "## Thresholds per case (Fig. 2-3)\n\n| material | d (um) | F_phi (G) | beds | u*t mean (m/s) | min | max | t_crit mean (s) | Shao & Lu, A_N = 0.111 |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [k, gr] : r.groups) {
    const auto& [mat, d, coh] = k;
    double mean = NAN, tc = NAN, mn = NAN, mx = NAN;
    if (!gr.ut.empty()) {
      mean = 0;
      for (double v : gr.ut) mean += v / gr.ut.size();
      mn = *std::min_element(gr.ut.begin(), gr.ut.end());
      mx = *std::max_element(gr.ut.begin(), gr.ut.end());
    }
    if (!gr.tcrit.empty()) {
      tc = 0;
      for (double v : gr.tcrit) tc += v / gr.tcrit.size();
    }
    md << "| " << mat << " | " << g(d * 1e6) << " | " << g(coh) << " | " << gr.beds << " | " << g(mean) << " | " << g(mn)
       << " | " << g(mx) << " | " << g(tc) << " | " << g(0.111 * fit::shao_lu_regressor(d, r.density.at(mat), coh, r.rho_f, r.grav)) << " |\n";
  }
}

// The summary's cost section: wall and CPU time and particle-steps, per phase.
void summary_cost(std::ostringstream& md, const std::vector<CaseResult>& results) {
  double wall = 0, ps = 0, bw = 0, tw = 0, rw = 0, bp = 0, tp = 0, rp = 0, cpu = 0, bc = 0, tc = 0, rc = 0;
  int probes = 0, at_rest = 0, built = 0, rate_runs = 0, eroded = 0;
  for (const auto& r : results) {
    for (const auto& q : r.rates) {
      ++rate_runs;
      eroded += q.ended_eroded;
    }
    wall += r.wall_s;
    ps += r.particle_steps;
    bw += r.bed_wall_s;
    tw += r.threshold_wall_s;
    rw += r.rates_wall_s;
    bp += r.bed_particle_steps;
    tp += r.threshold_particle_steps;
    rp += r.rates_particle_steps;
    probes += r.threshold_probes;
    at_rest += r.threshold_probes_at_rest;
    cpu += r.cpu_s;
    bc += r.bed_cpu_s;
    tc += r.threshold_cpu_s;
    rc += r.rates_cpu_s;
    built += r.bed_from_cache ? 0 : 1;
  }
  md << "\n## Cost\n\n" << results.size() << " cases, " << g(wall, 4) << " s of case wall time in all ("
     << g(results.empty() ? NAN : wall / results.size(), 4) << " s per case, one thread each), " << g(ps, 4)
     << " particle-steps (" << g(wall > 0 ? ps / wall : NAN, 3) << " per second of case wall time).\n\n"
     << "CPU time of the cases' threads: " << g(cpu, 4) << " s (" << g(results.empty() ? NAN : cpu / results.size(), 4)
     << " s per case; wall exceeds it when the machine is shared).\n\n"
     << "| phase | wall (s) | CPU (s) | CPU share | particle-steps |\n|---|---|---|---|---|\n"
     << "| bed build (" << built << " built, the others from the cache) | " << g(bw, 4) << " | " << g(bc, 4) << " | " << g(cpu > 0 ? 100 * bc / cpu : NAN, 3) << "% | " << g(bp, 4) << " |\n"
     << "| threshold search (" << probes << " probes, " << at_rest << " ended at rest) | " << g(tw, 4) << " | " << g(tc, 4) << " | " << g(cpu > 0 ? 100 * tc / cpu : NAN, 3) << "% | " << g(tp, 4) << " |\n"
     << "| rate runs (" << rate_runs << ", " << eroded << " ended with the bed eroded) | " << g(rw, 4) << " | " << g(rc, 4) << " | " << g(cpu > 0 ? 100 * rc / cpu : NAN, 3) << "% | " << g(rp, 4) << " |\n\n";
}

// ---- Launch at last contact, and how bonded beds fail (docs/calibration.md) ----------------

// The take-offs that carry both launch records, as the fits' samples; speeds over sqrt(g d)
// where `scaled` (to pool diameters), and the last contact's height above H_bed (d).
struct LaunchSamples {
  std::vector<fit::LaunchSample> criterion, last_contact;
  std::vector<double> height_d;
};

void add_launch_samples(const CaseResult& res, double grav, bool scaled, LaunchSamples& s) {
  const double v = scaled ? std::sqrt(grav * res.diameter_m) : 1.0;
  for (const auto& q : res.rates)
    for (const auto& t : q.takeoffs) {
      if (!t.has_last_contact) continue;
      const LaunchRecord& l = t.last_contact;
      s.criterion.push_back({t.speed_m_s / v, t.alpha_deg, t.beta_deg});
      s.last_contact.push_back({l.speed_m_s / v, l.alpha_deg, l.beta_deg});
      s.height_d.push_back(l.height_above_bed_d);
    }
}

// Both records' histograms of one quantity on a common range, one row per bin.
void launch_pdf_rows(const std::string& material, const std::vector<double>& a, const std::vector<double>& b,
                     double lo, double hi, std::vector<std::string>& rows) {
  const auto ha = histogram(a, lo, hi, 30), hb = histogram(b, lo, hi, 30);
  for (std::size_t k = 0; k < ha.size() && k < hb.size(); ++k)
    rows.push_back(material + "," + g(ha[k].first, 6) + "," + g(ha[k].second, 6) + "," + g(hb[k].second, 6));
}

// Fig. 7-8 analogues: speed (over sqrt(g d)), alpha and beta of the two records, per material.
// False when no take-off carries the launch at last contact (results written before it was).
bool write_launch_csv(Writer& w, const ReportData& r) {
  std::vector<std::string> rs, ra, rb;
  for (const auto& m : r.c.materials) {
    LaunchSamples s;
    for (const auto& res : r.results)
      if (res.material == m.name) add_launch_samples(res, r.grav, true, s);
    if (s.criterion.empty()) continue;
    std::vector<double> sp[2], al[2], be[2];
    for (int k = 0; k < 2; ++k)
      for (const auto& x : k == 0 ? s.criterion : s.last_contact) {
        sp[k].push_back(x.speed_m_s);
        al[k].push_back(x.alpha_deg);
        be[k].push_back(x.beta_deg);
      }
    const double smax = std::max({quantile(sp[0], 0.995), quantile(sp[1], 0.995), 1e-3});
    launch_pdf_rows(m.name, sp[0], sp[1], 0.0, smax, rs);
    const double amin = std::max(-180.0, std::min({quantile(al[0], 0.005), quantile(al[1], 0.005), 0.0}));
    const double amax = std::min(180.0, std::max({quantile(al[0], 0.995), quantile(al[1], 0.995), 1.0}));
    launch_pdf_rows(m.name, al[0], al[1], amin, amax, ra);
    const double lim = std::max({std::abs(quantile(be[0], 0.005)), std::abs(quantile(be[0], 0.995)),
                                 std::abs(quantile(be[1], 0.005)), std::abs(quantile(be[1], 0.995)), 1.0});
    launch_pdf_rows(m.name, be[0], be[1], -lim, lim, rb);
  }
  w.csv("fig7c_launch_speed_pdf.csv", "material,speed_over_sqrt_gd,pdf_criterion,pdf_last_contact", rs);
  w.csv("fig8c_launch_alpha_pdf.csv", "material,alpha_deg,pdf_criterion,pdf_last_contact", ra);
  w.csv("fig8d_launch_beta_pdf.csv", "material,beta_deg,pdf_criterion,pdf_last_contact", rb);
  return !rs.empty();
}

// The two records side by side: boxes at the criterion, a line at last contact.
void figure_launch(Writer& w, const ReportData& r) {
  if (!write_launch_csv(w, r)) return;  // nothing to plot
  const struct {
    const char *base, *title, *xlabel;
  } figs[] = {{"fig7c_launch_speed_pdf", "Take-off speed PDF at the criterion (boxes) and at last contact (lines)",
               "|V| / sqrt(g d)"},
              {"fig8c_launch_alpha_pdf", "Launch angle alpha PDF at the criterion (boxes) and at last contact (lines)",
               "alpha (deg)"},
              {"fig8d_launch_beta_pdf", "Lateral angle beta PDF at the criterion (boxes) and at last contact (lines)",
               "beta (deg)"}};
  for (const auto& f : figs) {
    std::string p = std::string("set title '") + f.title + "'\nset xlabel '" + f.xlabel +
                    "'\nset ylabel 'PDF'\nset style fill transparent solid 0.35\nplot ";
    const std::string file = quote(w.path(std::string(f.base) + ".csv"));
    bool first = true;
    int lt = 1;
    for (const auto& m : r.c.materials) {
      const std::string sel = "(strcol(1) eq '" + m.name + "' ? ";
      p += std::string(first ? "" : ", ") + file + " skip 1 using 2:" + sel + "$3 : NaN) with boxes lt " +
           std::to_string(lt) + " title '" + m.name + " criterion', " + file + " skip 1 using 2:" + sel +
           "$4 : NaN) with lines lw 2 lt " + std::to_string(lt) + " title '" + m.name + " last contact'";
      first = false;
      ++lt;
    }
    w.plot(f.base, p);
  }
}

// One record's fitted parameters as table cells: n, speed median and sigma_ln, alpha median and
// sigma_ln, beta mean and std.
std::string launch_fit_cells(const fit::LaunchFits& f) {
  auto cell = [](bool ok, double v) { return ok ? g(v) : std::string("n/a"); };
  return std::to_string(f.n) + " | " + cell(f.speed_ok, f.speed.median) + " | " + cell(f.speed_ok, f.speed.sigma_ln) +
         " | " + cell(f.alpha_ok, f.alpha.median) + " | " + cell(f.alpha_ok, f.alpha.sigma_ln) + " | " +
         cell(f.beta_ok, f.beta.mean) + " | " + cell(f.beta_ok, f.beta.std);
}

// The summary's "Launch at last contact": per (material, d, cohesion), the fits of both records
// of the same take-offs (pooled over the group's u*), and where the last contact was.
void summary_launch(std::ostringstream& md, const ReportData& r) {
  md << "\n## Launch at last contact\n\n";
  std::ostringstream rows;
  for (const auto& [k, gr] : r.groups) {
    const auto& [mat, d, coh] = k;
    LaunchSamples s;
    double criterion_d = 1.0;
    for (const auto& res : r.results)
      if (res.material == mat && res.diameter_m == d && res.cohesion_G == coh) {
        add_launch_samples(res, r.grav, false, s);
        criterion_d = res.takeoff_criterion_height_d;
      }
    if (s.criterion.empty()) continue;
    const fit::LaunchFits fc = fit::fit_launch_record(s.criterion), fl = fit::fit_launch_record(s.last_contact);
    const std::string group = "| " + mat + " | " + g(d * 1e6) + " | " + g(coh) + " | ";
    rows << group << "criterion (" << g(criterion_d) << " d) | " << launch_fit_cells(fc) << " | - |\n"
         << group << "last contact | " << launch_fit_cells(fl) << " | " << g(quantile(s.height_d, 0.5), 3) << " ["
         << g(quantile(s.height_d, 0.25), 3) << ", " << g(quantile(s.height_d, 0.75), 3) << "] |\n";
  }
  if (rows.str().empty()) {
    md << "No case result carries the launch at last contact (results written before it was recorded).\n\n";
    return;
  }
  md << "Both records of the same take-offs, pooled over each group's u*: the seed's, where the centre "
        "passes H_bed + 1 d, and the grain's state as it left its last contact. Fits as in Table 3: "
        "lognormal |V| and alpha (alpha > 0), normal beta. Figures `fig7c_launch_speed_pdf`, "
        "`fig8c_launch_alpha_pdf`, `fig8d_launch_beta_pdf`.\n\n"
     << "| material | d (um) | F_phi (G) | record | n | speed median (m/s) | speed sigma_ln | alpha median (deg) | "
        "alpha sigma_ln | beta mean (deg) | beta std (deg) | height above H_bed (d), median [quartiles] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
     << rows.str() << "\n";
}

// The first broken bonds of one set of probes, as a table row after `label`.
std::string bond_failure_row(const std::string& label, const std::vector<const ProbeRecord*>& probes, std::size_t all) {
  std::map<std::string, int> modes;
  std::vector<double> vert, expo, tbreak;
  int downstream = 0;
  for (const ProbeRecord* p : probes) {
    const BrokenBondRecord& b = p->first_broken_bond;
    ++modes[b.mode];
    vert.push_back(b.from_vertical_deg);
    expo.push_back(b.exposure_d);
    tbreak.push_back(b.time_s);
    downstream += std::abs(b.from_downstream_deg) < 90.0;
  }
  auto q3 = [](const std::vector<double>& v) {
    return g(quantile(v, 0.5), 3) + " [" + g(quantile(v, 0.25), 3) + ", " + g(quantile(v, 0.75), 3) + "]";
  };
  const double n = static_cast<double>(probes.size());
  return "| " + label + " | " + std::to_string(all) + " | " + std::to_string(probes.size()) + " | " +
         std::to_string(modes["tension"]) + " | " + std::to_string(modes["shear"]) + " | " +
         std::to_string(modes["separation"]) + " | " + q3(vert) + " | " + g(n > 0 ? 100.0 * downstream / n : NAN, 3) +
         "% | " + q3(expo) + " | " + q3(tbreak) + " |\n";
}

// The summary's "How bonded beds fail": over the threshold probes of the bonded cases, the
// first bond the wind broke in each: its mode, direction and exposure, per cohesion group.
void summary_bond_failures(std::ostringstream& md, const ReportData& r) {
  std::ostringstream rows;
  std::vector<const ProbeRecord*> every;
  std::size_t every_n = 0;
  for (const auto& [k, gr] : r.groups) {
    const auto& [mat, d, coh] = k;
    if (!(coh > 0.0)) continue;
    std::vector<const ProbeRecord*> broke;
    std::size_t n = 0;
    for (const auto& res : r.results)
      if (res.material == mat && res.diameter_m == d && res.cohesion_G == coh)
        for (const auto& p : res.probes) {
          ++n;
          if (p.has_broken_bond) broke.push_back(&p);
        }
    if (n == 0) continue;
    rows << bond_failure_row(mat + " " + g(d * 1e6) + " um " + g(coh) + " G", broke, n);
    every.insert(every.end(), broke.begin(), broke.end());
    every_n += n;
  }
  if (every_n == 0) return;
  md << "\n## How bonded beds fail\n\n"
        "The first bond the wind broke in each threshold probe of a bonded bed: its mode, the bond's direction "
        "(lower to upper grain centre) from the vertical and whether the upper grain lay downstream (|azimuth| < "
        "90 deg), the upper grain's exposure (its top above H_bed) and the time from the wind's start; medians "
        "[quartiles].\n\n"
        "| group | probes | with a broken bond | tension | shear | separation | from vertical (deg) | upper grain "
        "downstream | exposure (d) | time (s) |\n|---|---|---|---|---|---|---|---|---|---|\n"
     << rows.str() << bond_failure_row("all bonded", every, every_n) << "\n";
}

// ---- Scheme vs DEM, and the form comparison -------------------------------------------------

// One campaign point of the scheme-vs-DEM comparison: the DEM's measurement with its scatter
// (thresholds: bed mean and bed-to-bed standard deviation; rates: one bed's rate and its
// Poisson sigma) beside the scheme's prediction through libentrain.
struct SchemePoint {
  std::string quantity;  // "threshold" or "rate"
  std::string material;
  double d = 0.0, cohesion_G = 0.0, u_star = NAN;
  std::size_t beds = 0;
  double dem = NAN, scatter = NAN, scheme = NAN;
  bool steady = true, within = false;
};

struct SchemeComparison {
  std::string label;  // "seed forms", "selected forms"
  std::vector<SchemePoint> points;
  std::size_t thresholds = 0, thresholds_within = 0, rates = 0, rates_within3 = 0, rates_within2 = 0;
};

// The scheme's threshold and rate for a material, through the C API; NaN where it refuses.
struct LoadedScheme {
  entrain_scheme* s = nullptr;
  explicit LoadedScheme(const json& j) {
    const std::string text = j.dump();
    if (entrain_scheme_load_buffer(text.data(), text.size(), &s, nullptr) != ENTRAIN_OK) s = nullptr;
  }
  ~LoadedScheme() { entrain_scheme_free(s); }
  LoadedScheme(const LoadedScheme&) = delete;
  LoadedScheme& operator=(const LoadedScheme&) = delete;
  int material(const std::string& name) const {
    int m = -1;
    return s && entrain_scheme_material_index(s, name.c_str(), &m, nullptr) == ENTRAIN_OK ? m : -1;
  }
  double threshold(int m, double d, double coh) const {
    double ut = NAN;
    if (m < 0 || entrain_threshold(s, m, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, coh, nullptr, &ut, nullptr) != ENTRAIN_OK)
      return NAN;
    return ut;
  }
  double rate(int m, double d, double u, double ut) const {
    double r = NAN;
    if (m < 0 || entrain_rate(s, m, d, u, ut, &r, nullptr) != ENTRAIN_OK) return NAN;
    return r;
  }
};

double sample_std(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  double m = 0.0, ss = 0.0;
  for (double x : v) m += x / v.size();
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / (v.size() - 1));
}

// A written scheme (an object with its provenance); a report of results that determine no scheme
// gets null.
bool has_scheme(const json& scheme) { return scheme.is_object() && scheme.contains("provenance"); }

// Every threshold group and every rate point against the scheme. A threshold is within when
// |scheme/DEM - 1| <= max(bed-to-bed scatter / mean, 10%); a rate point within k sigma when
// |scheme - DEM| <= k Poisson sigma. The scheme's rate uses the scheme's own threshold, as a
// host would.
SchemeComparison compare_scheme(const ReportData& r, const json& scheme, const std::string& label) {
  SchemeComparison out;
  out.label = label;
  const LoadedScheme ls(scheme);
  for (const auto& [k, gr] : r.groups) {
    const auto& [mat, d, coh] = k;
    if (gr.ut.empty()) continue;
    SchemePoint p{"threshold", mat, d, coh, NAN, gr.ut.size()};
    for (double v : gr.ut) p.dem = (std::isnan(p.dem) ? 0.0 : p.dem) + v / gr.ut.size();
    p.scatter = sample_std(gr.ut);
    p.scheme = ls.threshold(ls.material(mat), d, coh);
    const double tol = std::max(std::isfinite(p.scatter) ? p.scatter / p.dem : 0.0, 0.10);
    p.within = std::fabs(p.scheme / p.dem - 1.0) <= tol;
    ++out.thresholds;
    out.thresholds_within += p.within;
    out.points.push_back(p);
  }
  for (const auto& res : r.results)
    for (const auto& q : res.rates) {
      const int m = ls.material(res.material);
      SchemePoint p{"rate", res.material, res.diameter_m, res.cohesion_G, q.u_star_m_s, 1};
      p.dem = q.rate_per_m2_s;
      p.scatter = q.rate_sigma_per_m2_s;
      p.scheme = ls.rate(m, res.diameter_m, q.u_star_m_s, ls.threshold(m, res.diameter_m, res.cohesion_G));
      p.steady = q.steady;
      const double dev = std::fabs(p.scheme - p.dem);
      p.within = dev <= 3.0 * p.scatter;
      if (p.steady) {
        ++out.rates;
        out.rates_within3 += p.within;
        out.rates_within2 += dev <= 2.0 * p.scatter;
      }
      out.points.push_back(p);
    }
  return out;
}

std::string percent(double x) { return std::isfinite(x) ? g(100.0 * x, 3) + "%" : "n/a"; }

void write_scheme_vs_dem_csv(Writer& w, const std::vector<SchemeComparison>& cs) {
  std::vector<std::string> rows;
  for (const auto& c : cs)
    for (const auto& p : c.points)
      rows.push_back(c.label + "," + p.quantity + "," + p.material + "," + g(p.d * 1e6, 6) + "," + g(p.cohesion_G, 6) + "," +
                     g(p.u_star, 6) + "," + std::to_string(p.beds) + "," + g(p.dem, 8) + "," + g(p.scatter, 8) + "," +
                     g(p.scheme, 8) + "," + g(p.scheme / p.dem - 1.0, 6) + "," + (p.steady ? "1" : "0") + "," +
                     (p.within ? "1" : "0"));
  w.csv("fig_scheme_vs_dem.csv",
        "scheme,quantity,material,diameter_um,cohesion_G,u_star_m_s,beds,dem,dem_scatter,scheme_value,relative_error,steady,"
        "within",
        rows);
}

// Two panels, thresholds and rates: the scheme's prediction against the DEM's measurement with
// its scatter, one point style per scheme, and the 1:1 line.
void plot_scheme_vs_dem(Writer& w, const std::vector<SchemeComparison>& cs) {
  const std::string f = quote(w.path("fig_scheme_vs_dem.csv"));
  std::string p = "set multiplot layout 1,2 title 'Scheme vs DEM (error bars: bed-to-bed scatter, Poisson sigma)'\n";
  const char* panels[][3] = {{"threshold", "u*_t DEM (m/s)", "u*_t scheme (m/s)"},
                             {"rate", "N_e DEM (m^{-2} s^{-1})", "N_e scheme (m^{-2} s^{-1})"}};
  for (const auto& pn : panels) {
    const bool rate = std::string(pn[0]) == "rate";
    p += std::string(rate ? "set logscale xy\n" : "unset logscale\n") + "set xlabel '" + pn[1] + "'\nset ylabel '" + pn[2] +
         "'\nset key inside top left\nplot x with lines lc rgb 'gray' title '1:1'";
    int pt = 7;
    for (const auto& c : cs) {
      p += ", " + f + " skip 1 using (strcol(1) eq '" + c.label + "' && strcol(2) eq '" + pn[0] +
           "' ? $8 : NaN):10:9 with xerrorbars pt " + std::to_string(pt) + " title '" + c.label + "'";
      pt += 2;
    }
    p += "\n";
  }
  w.plot("fig_scheme_vs_dem", p + "unset multiplot");
}

void summary_scheme_vs_dem(std::ostringstream& md, const std::vector<SchemeComparison>& cs) {
  if (cs.empty()) return;  // no scheme to compare
  md << "## Scheme vs DEM\n\n"
        "Every campaign point against the scheme through libentrain: thresholds as the bed mean with the bed-to-bed "
        "standard deviation, rates per bed with their Poisson sigma, the scheme's rate at the scheme's own threshold "
        "(as a host uses it). Figure `fig_scheme_vs_dem.png`, data `fig_scheme_vs_dem.csv`.\n\n";
  for (const auto& c : cs) {
    md << "### " << c.label << "\n\n" << "Thresholds within max(scatter, 10%): " << c.thresholds_within << " of "
       << c.thresholds << "; steady rate points within 3 Poisson sigma: " << c.rates_within3 << " of " << c.rates << " ("
       << percent(c.rates ? double(c.rates_within3) / c.rates : NAN) << "; within 2 sigma: " << c.rates_within2 << ").\n\n";
    md << "| quantity | material | d (um) | F_phi (G) | u* (m/s) | DEM | scatter / sigma | scheme | error | within |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : c.points)
      md << "| " << p.quantity << (p.steady ? "" : " (not steady)") << " | " << p.material << " | " << g(p.d * 1e6) << " | "
         << g(p.cohesion_G) << " | " << g(p.u_star) << " | " << g(p.dem) << " | " << g(p.scatter, 3) << " | " << g(p.scheme)
         << " | " << percent(p.scheme / p.dem - 1.0) << " | " << (p.within ? "yes" : "no") << " |\n";
    md << "\n";
  }
}

std::string law_name(fit::Law l) {
  switch (l) {
    case fit::Law::threshold: return "threshold";
    case fit::Law::rate: return "rate";
    case fit::Law::takeoff_speed: return "take-off speed";
    case fit::Law::takeoff_angle_alpha: return "alpha";
  }
  return "";
}

void summary_form_comparison(std::ostringstream& md, const fit::SchemeFit& sf) {
  md << "## Form comparison\n\n"
        "Each candidate fitted by maximum likelihood to the campaign; held-out error leaving one physical bed out "
        "(and one cohesion level or diameter out where the campaign has more than two); AIC and BIC from the fit's "
        "likelihood; for rates QAIC/QBIC, the likelihood divided by the over-dispersion phi (Pearson chi^2 / (n - k) of "
        "the largest candidate, >= 1). A candidate replaces the seed's form when the campaign has at least 3 beds, its AIC is at least 2 "
        "below the seed form's and its held-out error is no larger in every split (docs/calibration.md).\n\n";
  for (const auto& m : sf.materials)
    for (const auto& ls : m.forms.laws) {
      md << "### " << m.material << ": " << law_name(ls.law) << "\n\nHeld-out measure: " << ls.heldout_measure << ". "
         << ls.reason << ".\n\n| form | parameters | k | n | ln L | AIC | BIC | phi | held-out bed | cohesion | diameter | KS p | |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (std::size_t j = 0; j < ls.candidates.size(); ++j) {
        const fit::FormCandidate& c = ls.candidates[j];
        std::string ps;
        for (const auto& p : c.params) ps += (ps.empty() ? "" : ", ") + p.name + " = " + g(p.estimate.value);
        md << "| " << c.form << " | " << (c.identifiable ? ps : "not determined") << " | " << c.k << " | " << c.n << " | "
           << g(c.log_likelihood, 6) << " | " << g(c.aic, 6) << " | " << g(c.bic, 6) << " | " << g(c.dispersion, 3) << " | "
           << g(c.heldout_bed) << " | "
           << g(c.heldout_cohesion) << " | " << g(c.heldout_diameter) << " | " << (c.ks_p >= 0 ? g(c.ks_p, 3) : "-") << " | "
           << (j == ls.selected ? "selected" : "") << " |\n";
      }
      md << "\n";
    }
}

// The seed-forms scheme and, when the written one differs, the written one.
std::vector<SchemeComparison> scheme_comparisons(const ReportData& r, const json& scheme) {
  if (!has_scheme(scheme)) return {};  // results that determine no scheme (a threshold study)
  SchemeWriteInfo info;
  info.producer = scheme["provenance"].value("producer", "");
  info.date_utc = scheme["provenance"].value("date", "");
  std::vector<SchemeComparison> out;
  try {
    const json seed = scheme_json(r.sf, r.c, r.results, info, SchemeForms::seed);
    out.push_back(compare_scheme(r, seed, "seed forms"));
  } catch (const std::runtime_error&) {
    // the results do not determine the seed forms: only the written scheme is compared
  }
  if (out.empty() || scheme.value("version", 1) != 1) out.push_back(compare_scheme(r, scheme, "written scheme"));
  return out;
}

// summary.md's provenance line of the scheme, or why there is none.
std::string scheme_provenance(const json& scheme) {
  if (!has_scheme(scheme))
    return "none: the results do not determine one (e.g. a threshold study without rate runs above the "
           "threshold); thresholds and figures below";
  return "`../scheme.json` (producer `" + scheme["provenance"].value("producer", "") + "`, " +
         scheme["provenance"].value("date", "") + ")";
}

// summary.md: provenance, Table 3 per material, thresholds, cost, the figures written.
std::string summary_markdown(const ResultStore& store, const ReportData& r, const json& scheme,
                             const ReportSummary& written, const std::vector<SchemeComparison>& vs_dem) {
  const Campaign& c = r.c;
  const std::vector<CaseResult>& results = r.results;
  std::ostringstream md;
  md << "# Calibration report: " << c.name << "\n\n";
  md << "Campaign `" << c.name << "` (hash `" << store.hash() << "`), accuracy preset `" << c.accuracy.name << "`, "
     << results.size() << " of " << enumerate_cases(c).size() << " cases, runner `"
     << (results.empty() ? "" : results.front().runner) << "`. Scheme: " << scheme_provenance(scheme) << ".\n\n";
  md << "Intervals are 95% bootstrap intervals over beds (" << r.sf.options.bootstrap_replicates
     << " replicates, whole beds resampled, expanded for the number of beds); n is the number of samples behind a value. "
        "KS p-values are against the fitted distribution with estimated parameters (conservative).\n\n";
  for (const auto& m : r.sf.materials) summary_table3(md, m);
  summary_thresholds(md, r);
  summary_launch(md, r);
  summary_bond_failures(md, r);
  summary_scheme_vs_dem(md, vs_dem);
  summary_form_comparison(md, r.sf);
  summary_cost(md, results);
  md << "## Figures\n\n";
  for (const auto& f : written.figures) md << "- `" << f << ".png` (data: `" << f << "*.csv`, script: `" << f << ".gp`)\n";
  for (const auto& wn : written.warnings) md << "\n> warning: " << wn << "\n";
  return md.str();
}

}  // namespace

std::string gnuplot_program() {
  const char* e = std::getenv("ENTRAIN_GNUPLOT");
  return (e && *e) ? std::string(e) : std::string("gnuplot");
}

ReportSummary write_report(const ResultStore& store, const fit::SchemeFit& sf, const json& scheme,
                           const std::string& dir) {
  Writer w(dir);
  const std::vector<CaseResult> results = store.load_all();
  const ReportData r = report_data(store.campaign(), results, sf);
  write_threshold_csv(w, r);
  write_shao_lu_curves(w, r);
  write_published_curves(w, r);
  plot_thresholds(w, r.c);
  figure_response_time(w, r);
  figure_rate(w, r);
  figure_speed(w, r);
  figure_angles(w, r);
  figure_launch(w, r);
  const std::vector<SchemeComparison> vs_dem = scheme_comparisons(r, scheme);
  if (!vs_dem.empty()) {
    write_scheme_vs_dem_csv(w, vs_dem);
    plot_scheme_vs_dem(w, vs_dem);
  }
  const std::string sp = w.path("summary.md");
  write_file_atomic(sp, summary_markdown(store, r, scheme, w.summary, vs_dem));
  w.summary.summary_path = sp;
  return w.summary;
}

}  // namespace entrain::cal
