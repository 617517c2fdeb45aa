// The report's "Launch at last contact" (both launch records of every take-off, fitted side by
// side, Fig. 7-8 analogues) and "How bonded beds fail" (the first broken bond of each probe).
#include "calibrate/core/report_launch.hpp"

#include <map>
#include <sstream>

#include "calibrate/fit/launch_fit.hpp"

namespace entrain::cal::report_parts {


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
    const std::string file = quote(std::string(f.base) + ".csv");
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

}  // namespace entrain::cal::report_parts
