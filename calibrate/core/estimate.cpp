#include "calibrate/core/estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

// Cost model from measured cases: per (material, d) the bed build, and per (material, d,
// cohesion) the threshold search and the rate runs per u* level; a target case takes the
// nearest measured diameter of its material, its cost interpolated linearly in cohesion.
// Wall time on P cores: the beds are the scheduling units (a worker runs all cases of one
// bed), so the time is at least the total over P and at least the longest bed.
namespace entrain::cal {
namespace {

struct Mean {
  double sum = 0;
  int n = 0;
  double mean() const { return n ? sum / n : 0.0; }
};

// The sample's measured costs.
struct SampleCosts {
  bool cpu = false;  // CPU seconds where recorded (a loaded machine inflates wall time), else wall
  std::map<std::pair<std::string, double>, Mean> bed;  // (material, d): bed build
  // (material, d, cohesion): threshold search, and rate runs per u* level
  std::map<std::tuple<std::string, double, double>, std::pair<Mean, Mean>> phase;
  std::map<std::string, double> density;  // material -> density
};

SampleCosts measure(const std::vector<CaseResult>& results) {
  SampleCosts s;
  s.cpu = std::all_of(results.begin(), results.end(), [](const CaseResult& r) { return r.cpu_s > 0.0; });
  for (const auto& r : results) {
    const double bs = s.cpu ? r.bed_cpu_s : r.bed_wall_s, ts = s.cpu ? r.threshold_cpu_s : r.threshold_wall_s,
                 rs = s.cpu ? r.rates_cpu_s : r.rates_wall_s;
    if (!r.bed_from_cache) { s.bed[{r.material, r.diameter_m}].sum += bs; s.bed[{r.material, r.diameter_m}].n++; }
    auto& ph = s.phase[{r.material, r.diameter_m, r.cohesion_G}];
    ph.first.sum += ts;
    ph.first.n++;
    if (!r.rates.empty()) { ph.second.sum += rs / r.rates.size(); ph.second.n++; }
  }
  for (const auto& r : results) s.density[r.material] = r.density_kg_m3;
  return s;
}

double nearest(double want, const std::vector<double>& have) {
  double best = have.front();
  for (double h : have) if (std::abs(std::log(std::max(h, 1e-9) / std::max(want, 1e-9))) < std::abs(std::log(std::max(best, 1e-9) / std::max(want, 1e-9)))) best = h;
  return best;
}

// The projected cost of one target case, and the sample it was projected from.
struct CaseCost {
  std::string material;  // of the sample used
  double diameter_m = 0.0;
  std::string cohesions;  // "lo" or "lo-hi" (G)
  double scale = 0.0;
  double bed_s = 0.0, threshold_s = 0.0, rates_s = 0.0;
};

CaseCost project(const SampleCosts& s, const CaseSpec& c, std::size_t nu) {
  CaseCost k;
  // The sample of the same material, else the one of the nearest density.
  std::string mat = c.material.name;
  if (!s.density.count(mat)) {
    double best = 1e300;
    for (const auto& [m, rho] : s.density)
      if (std::abs(std::log(rho / c.material.density_kg_m3)) < best) {
        best = std::abs(std::log(rho / c.material.density_kg_m3));
        mat = m;
      }
  }
  std::vector<double> ds, cs;
  for (const auto& [key, a] : s.phase) if (std::get<0>(key) == mat) ds.push_back(std::get<1>(key));
  const double d = nearest(c.diameter_m, ds);
  for (const auto& [key, a] : s.phase) if (std::get<0>(key) == mat && std::get<1>(key) == d) cs.push_back(std::get<2>(key));
  // Cohesion: linear between the measured levels that bracket it (0 G is a level like any
  // other), the nearest level outside them.
  std::sort(cs.begin(), cs.end());
  const auto above = std::upper_bound(cs.begin(), cs.end(), c.cohesion_G);
  const double coh_lo = above == cs.begin() ? cs.front() : *(above - 1);
  const double coh_hi = above == cs.begin() || above == cs.end() ? coh_lo : *above;
  const double wt = coh_hi > coh_lo ? (c.cohesion_G - coh_lo) / (coh_hi - coh_lo) : 0.0;
  const auto& pl = s.phase.at({mat, d, coh_lo});
  const auto& ph_hi = s.phase.at({mat, d, coh_hi});
  const double thr_s = (1.0 - wt) * pl.first.mean() + wt * ph_hi.first.mean();
  const double rate_s = (1.0 - wt) * pl.second.mean() + wt * ph_hi.second.mean();
  char used[96];
  if (wt > 0.0) std::snprintf(used, sizeof used, "%g-%g", coh_lo, coh_hi);
  else std::snprintf(used, sizeof used, "%g", coh_lo);
  // Same box, grains and windows in seconds: the cost scales with the steps, 1/dt, and
  // dt ~ t_c = pi d sqrt(rho_p / (3 E)) (Eq. 4 with k_n = pi d E / 4).
  const double scale = (d / c.diameter_m) * std::sqrt(s.density.at(mat) / c.material.density_kg_m3);
  k.material = mat;
  k.diameter_m = d;
  k.cohesions = used;
  k.scale = scale;
  k.bed_s = (s.bed.count({mat, d}) ? s.bed.at({mat, d}).mean() : 0.0) * scale;
  k.threshold_s = thr_s * scale;
  k.rates_s = rate_s * nu * scale;
  return k;
}

}  // namespace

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
  const SampleCosts s = measure(results);
  std::printf("Cost measure: %s.\n\n", s.cpu ? "CPU seconds of each case's thread" : "wall seconds (no CPU times recorded)");
  const std::size_t nu = target.u_star.values.size();
  double total = 0, longest = 0;
  std::size_t ncases = 0;
  std::map<std::string, double> bed_cost;
  std::printf("| material | d (um) | cohesion (G) | sample used (material, d, G) | scale | bed build (s) | threshold (s) | rates (s, %zu u*) | case (s) |\n|---|---|---|---|---|---|---|---|---|\n", nu);
  for (const auto& c : enumerate_cases(target)) {
    const CaseCost k = project(s, c, nu);
    const bool first_of_bed = !bed_cost.count(c.bed_key);
    const double cost = (first_of_bed ? k.bed_s : 0.0) + k.threshold_s + k.rates_s;
    bed_cost[c.bed_key] += cost;
    total += cost;
    ++ncases;
    if (c.repeat == 0)
      std::printf("| %s | %g | %g | %s, %g, %s | %.3f | %.1f | %.1f | %.1f | %.1f |\n", c.material.name.c_str(), c.diameter_m * 1e6,
                  c.cohesion_G, k.material.c_str(), k.diameter_m * 1e6, k.cohesions.c_str(), k.scale, k.bed_s,
                  k.threshold_s, k.rates_s, cost);
  }
  for (const auto& [key, v] : bed_cost) longest = std::max(longest, v);
  const double wall = std::max(total / cores, longest);
  std::printf("\ntarget \"%s\": %zu cases on %zu beds, %.0f core-s (%.2f core-h) in all; on %d cores about %.0f s (%.2f h); "
              "longest bed %.0f s.\n", target.name.c_str(), ncases, bed_cost.size(), total, total / 3600.0, cores, wall,
              wall / 3600.0, longest);
  return 0;
}

}  // namespace entrain::cal
