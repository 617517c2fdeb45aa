#include "dem/bed/bed_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"

namespace entrain::dem::bed {

double sphere_slab_volume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r) - zc;
  const double hi = std::min(b, zc + r) - zc;
  if (!(hi > lo)) return 0.0;
  auto F = [r](double t) { return common::kPi * (r * r * t - t * t * t / 3.0); };
  return F(hi) - F(lo);
}

double solid_fraction(const Packing& p, double z_lo, double z_hi) {
  if (!(z_hi > z_lo) || !(p.lx_m > 0.0) || !(p.ly_m > 0.0)) return 0.0;
  double v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) v += sphere_slab_volume(p.z[i], p.r[i], z_lo, z_hi);
  return v / (p.lx_m * p.ly_m * (z_hi - z_lo));
}

std::vector<double> solid_fraction_profile(const Packing& p, double dz, double z_max) {
  const std::size_t nb = dz > 0.0 ? static_cast<std::size_t>(std::ceil(z_max / dz)) : 0;
  std::vector<double> vol(nb, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double lo = p.z[i] - p.r[i], hi = p.z[i] + p.r[i];
    const long b0 = std::max(0L, static_cast<long>(std::floor(lo / dz)));
    const long b1 = std::min(static_cast<long>(nb) - 1, static_cast<long>(std::floor(hi / dz)));
    for (long b = b0; b <= b1; ++b)
      vol[static_cast<std::size_t>(b)] += sphere_slab_volume(p.z[i], p.r[i], b * dz, (b + 1) * dz);
  }
  for (double& v : vol) v /= p.lx_m * p.ly_m * dz;
  return vol;
}

std::vector<int> contact_counts(const Packing& p, double gap) {
  const std::size_t n = p.size();
  std::vector<int> cnt(n, 0);
  if (n == 0) return cnt;
  double rmax = 0.0, zmin = p.z[0], zmax = p.z[0];
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.r[i]);
    zmin = std::min(zmin, p.z[i]);
    zmax = std::max(zmax, p.z[i]);
  }
  const double cell = 2.0 * rmax + gap;
  const int nx = std::max(1, static_cast<int>(p.lx_m / cell));
  const int ny = std::max(1, static_cast<int>(p.ly_m / cell));
  const int nz = std::max(1, static_cast<int>((zmax - zmin) / cell) + 1);
  const double cx = p.lx_m / nx, cy = p.ly_m / ny;
  auto wrap = [](double v, double L) {
    v = std::fmod(v, L);
    return v < 0 ? v + L : v;
  };
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx) * ny * nz);
  std::vector<int> ci(n), cj(n), ck(n);
  for (std::size_t i = 0; i < n; ++i) {
    ci[i] = std::min(nx - 1, static_cast<int>(wrap(p.x[i], p.lx_m) / cx));
    cj[i] = std::min(ny - 1, static_cast<int>(wrap(p.y[i], p.ly_m) / cy));
    ck[i] = std::min(nz - 1, static_cast<int>((p.z[i] - zmin) / cell));
    cells[(static_cast<std::size_t>(ck[i]) * ny + cj[i]) * nx + ci[i]].push_back(i);
  }
  // Visit each distinct neighbouring cell once (fewer than 3 cells along an axis wrap onto
  // themselves), then count each pair i < j once.
  auto offsets = [](int ncell) {
    std::vector<int> o;
    for (int d = -1; d <= 1; ++d) {
      const int v = ((d % ncell) + ncell) % ncell;
      if (std::find(o.begin(), o.end(), v) == o.end()) o.push_back(v);
    }
    return o;
  };
  const auto ox = offsets(nx), oy = offsets(ny);
  for (std::size_t i = 0; i < n; ++i) {
    for (int dk = -1; dk <= 1; ++dk) {
      const int kk = ck[i] + dk;
      if (kk < 0 || kk >= nz) continue;
      for (int dy : oy) {
        const int jj = (cj[i] + dy) % ny;
        for (int dx : ox) {
          const int ii = (ci[i] + dx) % nx;
          for (std::size_t j : cells[(static_cast<std::size_t>(kk) * ny + jj) * nx + ii]) {
            if (j <= i) continue;
            double ddx = p.x[i] - p.x[j], ddy = p.y[i] - p.y[j];
            const double ddz = p.z[i] - p.z[j];
            ddx -= p.lx_m * std::round(ddx / p.lx_m);
            ddy -= p.ly_m * std::round(ddy / p.ly_m);
            const double reach = p.r[i] + p.r[j] + gap;
            if (ddx * ddx + ddy * ddy + ddz * ddz < reach * reach) {
              ++cnt[i];
              ++cnt[j];
            }
          }
        }
      }
    }
  }
  return cnt;
}

double mean_coordination(const Packing& p, double z_lo, double z_hi, double gap) {
  const auto cnt = contact_counts(p, gap);
  double sum = 0.0;
  std::size_t m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.z[i] >= z_lo && p.z[i] <= z_hi) {
      sum += cnt[i];
      ++m;
    }
  }
  return m ? sum / static_cast<double>(m) : 0.0;
}

double max_top(const Packing& p) {
  double t = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) t = std::max(t, p.z[i] + p.r[i]);
  return t;
}

double surface_height(const Packing& p, double d) {
  const double top = max_top(p);
  const double dz = d / 20.0;
  const auto prof = solid_fraction_profile(p, dz, top);
  double bulk = 0.0;
  int m = 0;
  for (std::size_t b = 0; b < prof.size(); ++b) {
    const double z = (b + 0.5) * dz;
    if (z >= 2.0 * d && z <= 0.5 * top) {
      bulk += prof[b];
      ++m;
    }
  }
  if (m == 0) return top;
  bulk /= m;
  for (std::size_t b = prof.size(); b-- > 0;)
    if (prof[b] >= 0.5 * bulk) return (b + 1) * dz;
  return 0.0;
}

}  // namespace entrain::dem::bed
