// The half neighbour list (pair_list.hpp): grains binned in cells of side >= cutoff, re-sorted
// into cell order at the step's rebuilds, pairs found through the 27-cell stencil (wrapped on
// periodic axes), and the history of pairs that stay listed carried over. Compiled with
// -ffp-contract=off (dem/CMakeLists.txt): the distance test must round as it always has.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "dem/contact/coefficients.hpp"
#include "dem/contact/geometry.hpp"
#include "dem/core/engine_impl.hpp"

namespace entrain::dem {

namespace {

/// The cell grid: linear index (iz * ny + iy) * nx + ix, so that periodic partners lie within
/// the same z-layers, which keeps the index spread of each thread's pairs small. A box much
/// larger than the grains (open boundaries, a few grains) would need a huge grid: the cell count
/// is capped at max(4096, 4 N) by enlarging the cells (grains outside the box are clamped into
/// the border cells, which stays correct).
struct CellGrid {
  int nc[3] = {1, 1, 1};
  double inv_cell[3] = {0.0, 0.0, 0.0};
  std::vector<std::int32_t> cell_of;  ///< each grain's cell (grain order of the call)
  std::vector<std::int32_t> count;    ///< first grain of each cell in cell order; ncell + 1
};

CellGrid make_grid(const double* const pos[3], std::size_t n, const double lo[3],
                   const double L[3], double cut) {
  CellGrid g;
  // No grains left (a wind run can strip a bed): cut is 0, use one cell rather than loop.
  double side = cut > 0.0 ? cut : std::max({L[0], L[1], L[2], 1.0});
  const double cap = std::max<double>(4096.0, 4.0 * static_cast<double>(n));
  for (;;) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) total *= std::max(1.0, std::floor(L[a] / side));
    if (total <= cap) break;
    side *= 1.25;
  }
  for (int a = 0; a < 3; ++a) {
    g.nc[a] = std::max(1, static_cast<int>(std::floor(L[a] / side)));
    g.inv_cell[a] = g.nc[a] / L[a];
  }
  const std::size_t ncell = static_cast<std::size_t>(g.nc[0]) * g.nc[1] * g.nc[2];
  g.cell_of.resize(n);
  g.count.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int a = 0; a < 3; ++a) {
      int k = static_cast<int>(std::floor((pos[a][i] - lo[a]) * g.inv_cell[a]));
      c[a] = std::min(std::max(k, 0), g.nc[a] - 1);
    }
    g.cell_of[i] = (c[2] * g.nc[1] + c[1]) * g.nc[0] + c[0];
    ++g.count[g.cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) g.count[c + 1] += g.count[c];
  return g;
}

/// Neighbour cells of cell c: the 27-stencil, wrapped on periodic axes, clipped otherwise,
/// deduplicated (small periodic boxes have fewer than 3 cells along an axis).
void stencil(const CellGrid& g, int c, const bool per[3], std::vector<std::int32_t>& nb) {
  const int* nc = g.nc;
  const int cx = c % nc[0], cy = (c / nc[0]) % nc[1], cz = c / (nc[0] * nc[1]);
  nb.clear();
  for (int dz = -1; dz <= 1; ++dz) {
    const int z = cz + dz;
    if (z < 0 || z >= nc[2]) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      int y = cy + dy;
      if (y < 0 || y >= nc[1]) {
        if (!per[1]) continue;
        y = (y + nc[1]) % nc[1];
      }
      for (int dx = -1; dx <= 1; ++dx) {
        int x = cx + dx;
        if (x < 0 || x >= nc[0]) {
          if (!per[0]) continue;
          x = (x + nc[0]) % nc[0];
        }
        nb.push_back((z * nc[1] + y) * nc[0] + x);
      }
    }
  }
  std::sort(nb.begin(), nb.end());
  nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
}

/// A listed pair that carries state (bond or history), under its new indices, keyed by
/// (new i, new j) with i < j.
struct Carried {
  std::uint64_t key;
  Pair q;
};

template <class ListIndex>
std::vector<Carried> carried_pairs(const PairList& pairs, ListIndex&& list_index,
                                   const std::vector<std::int32_t>& inv) {
  std::vector<Carried> old;
  old.reserve(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Pair q = pairs.get(k);
    const bool state = (q.flags & kBonded) || q.hx != 0.0 || q.hy != 0.0 || q.hz != 0.0 ||
                       q.fn != 0.0;
    if (!state) continue;
    const std::int64_t a = list_index(q.i), c = list_index(q.j);
    if (a < 0 || c < 0) continue;  // removal already reported its bonds
    std::int32_t ni = inv[a], nj = inv[c];
    if (ni > nj) std::swap(ni, nj);
    Carried o{(static_cast<std::uint64_t>(ni) << 32) | static_cast<std::uint32_t>(nj), q};
    o.q.i = ni;
    o.q.j = nj;
    old.push_back(o);
  }
  std::sort(old.begin(), old.end(), [](const Carried& u, const Carried& v) { return u.key < v.key; });
  return old;
}

/// Finds the pairs of each grain in index order and gives them the history they carried.
/// Grains are visited in index order, so the carried pairs of grain i are the run of `old` from
/// the cursor on (keys i << 32 | j), and each grain's pairs form one segment of `fresh`, sorted
/// by j on its own: the same half list, ordered by (i, j), as one global sort. Sorted grains
/// (members[m] == m) skip whole cells below i; the stencil is recomputed only when the cell
/// changes (grains are in cell order).
struct PairScan {
  const CellGrid& grid;
  const std::vector<std::int32_t>& members;  ///< grains by cell (current indices)
  const std::vector<std::int32_t>& cell;     ///< each grain's cell (current indices)
  const double *X, *Y, *Z, *R, *M;
  bool sorted;
  bool per[3];
  double L[2], halfL[2];
  double skin, E;
  bool bonds_on;
  const std::vector<Carried>& old;
  std::vector<std::uint8_t> used;

  void run(std::size_t n, std::vector<Pair>& fresh) {
    used.assign(old.size(), 0);
    std::vector<std::int32_t> nb;
    std::size_t oc = 0;  // first carried pair with key >= i << 32
    int stencil_of = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (cell[i] != stencil_of) {
        stencil_of = cell[i];
        stencil(grid, stencil_of, per, nb);
      }
      const std::size_t seg = fresh.size();
      list_pairs_of(static_cast<std::int32_t>(i), nb, fresh);
      std::sort(fresh.begin() + static_cast<std::ptrdiff_t>(seg), fresh.end(),
                [](const Pair& u, const Pair& v) { return u.j < v.j; });
      const std::uint64_t key_i = static_cast<std::uint64_t>(i) << 32;
      while (oc < old.size() && old[oc].key < key_i) ++oc;
      carry_history(key_i, oc, seg, fresh);
    }
  }

  void list_pairs_of(std::int32_t si, const std::vector<std::int32_t>& nb, std::vector<Pair>& fresh) {
    const double xi = X[si], yi = Y[si], zi = Z[si], ri = R[si], mi = M[si];
    for (int cc : nb) {
      std::int32_t m0 = grid.count[cc];
      const std::int32_t m1 = grid.count[cc + 1];
      if (sorted) {
        if (m1 <= si + 1) continue;
        m0 = std::max(m0, si + 1);
      }
      for (std::int32_t m = m0; m < m1; ++m) {
        const std::int32_t j = members[m];
        if (j <= si) continue;
        double dx = X[j] - xi, dy = Y[j] - yi, dz = Z[j] - zi;
        if (per[0]) dx = contact::minimum_image(dx, L[0], halfL[0]);
        if (per[1]) dy = contact::minimum_image(dy, L[1], halfL[1]);
        const double rc = ri + R[j] + skin;
        if (dx * dx + dy * dy + dz * dz >= rc * rc) continue;
        Pair q;
        q.i = si;
        q.j = j;
        const contact::ContactStiffness s = contact::pair_stiffness(ri, R[j], mi, M[j], E);
        q.kn = s.kn;
        q.sq = s.sq;
        fresh.push_back(q);
      }
    }
  }

  void carry_history(std::uint64_t key_i, std::size_t oc, std::size_t seg, std::vector<Pair>& fresh) {
    std::size_t o = oc;
    for (std::size_t k = seg; k < fresh.size() && o < old.size(); ++k) {
      Pair& q = fresh[k];
      const std::uint64_t key = key_i | static_cast<std::uint32_t>(q.j);
      while (o < old.size() && old[o].key < key) ++o;  // both runs ascend in j
      if (o < old.size() && old[o].key == key) {
        q.hx = old[o].q.hx;
        q.hy = old[o].q.hy;
        q.hz = old[o].q.hz;
        q.fn = old[o].q.fn;
        q.flags = bonds_on ? old[o].q.flags : 0u;
        used[o] = 1;
      }
    }
  }
};

/// Wrap a periodic axis into [lo, hi).
void wrap_axis(double* v, std::size_t n, double lo, double hi, double L) {
  for (std::size_t i = 0; i < n; ++i) {
    double& x = v[i];
    if (x < lo || x >= hi) {
      x -= L * std::floor((x - lo) / L);
      if (x >= hi) x -= L;  // rounding
    }
  }
}

}  // namespace

double Engine::Impl::list_cutoff() {
  const Box& b = cfg.box;
  const bool per[2] = {b.x_lo == Boundary::periodic, b.y_lo == Boundary::periodic};
  const double L[2] = {b.hi.x - b.lo.x, b.hi.y - b.lo.y};
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  skin = cfg.skin_m > 0.0 ? cfg.skin_m : 0.2 * rmax;
  const double cut = 2.0 * rmax + skin;
  for (int a = 0; a < 2; ++a)
    if (per[a] && cut > 0.5 * L[a]) {
      std::ostringstream s;
      s << "box: periodic length along " << (a == 0 ? "x" : "y") << " (" << L[a]
        << " m) must be at least twice the neighbour cutoff (largest diameter + skin = " << cut
        << " m)";
      throw ConfigError(s.str());
    }
  return cut;
}

void Engine::Impl::rebuild(bool sort) {
  const std::size_t n = p.size();
  const Box& b = cfg.box;
  const bool per[3] = {b.x_lo == Boundary::periodic, b.y_lo == Boundary::periodic, false};
  const double lo[3] = {b.lo.x, b.lo.y, b.lo.z}, hi[3] = {b.hi.x, b.hi.y, b.hi.z};
  const double L[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  const double cut = list_cutoff();

  // Wrap periodic axes into [lo, hi): the grains themselves when sorting, else copies.
  double* pos[3] = {p.x.data(), p.y.data(), p.z.data()};
  std::vector<double> wrapped[2];
  for (int a = 0; a < 2; ++a) {
    if (!sort) {
      wrapped[a].assign(pos[a], pos[a] + n);
      pos[a] = wrapped[a].data();
    }
    if (per[a]) wrap_axis(pos[a], n, lo[a], hi[a], L[a]);
  }

  const CellGrid grid = make_grid(pos, n, lo, L, cut);
  std::vector<std::int32_t> perm(n);  // perm[new] = old
  std::vector<std::int32_t> members;   // grains by cell (new indices), for the stencil loop
  {
    std::vector<std::int32_t> fill(grid.count.begin(), grid.count.end() - 1);
    for (std::size_t i = 0; i < n; ++i) perm[fill[grid.cell_of[i]]++] = static_cast<std::int32_t>(i);
    if (sort) {
      members.resize(n);
      std::iota(members.begin(), members.end(), 0);
    } else {
      members = perm;
      std::iota(perm.begin(), perm.end(), 0);
    }
  }
  std::vector<std::int32_t> inv(n);
  for (std::size_t k = 0; k < n; ++k) inv[perm[k]] = static_cast<std::int32_t>(k);
  const std::vector<Carried> old =
      carried_pairs(pairs, [this](std::int32_t k) { return list_index(k); }, inv);

  // Permute the grains into cell order.
  if (sort) {
    for_each_column(p, [&](auto& column) { permute(column, perm); });
    walls.permute(perm);
  }
  std::vector<std::int32_t> cell_sorted(n);
  for (std::size_t k = 0; k < n; ++k) cell_sorted[k] = grid.cell_of[perm[k]];

  const double* X = sort ? p.x.data() : pos[0];
  const double* Y = sort ? p.y.data() : pos[1];
  PairScan scan{grid, members, cell_sorted, X, Y, p.z.data(), p.radius.data(), p.mass.data(),
                sort, {per[0], per[1], per[2]}, {L[0], L[1]}, {0.5 * L[0], 0.5 * L[1]}, skin,
                cfg.material.youngs_modulus_Pa, cfg.effects.bonds, old, {}};
  std::vector<Pair> fresh;
  fresh.reserve(pairs.size() + n);
  scan.run(n, fresh);
  if (cfg.effects.bonds) {
    std::vector<Pair> carried(old.size());
    for (std::size_t k = 0; k < old.size(); ++k) carried[k] = old[k].q;
    lose_unlisted_bonds(carried, scan.used, X, Y, p.z.data());
  }
  pairs.assign(fresh);
  p.x_ref = p.x;
  p.y_ref = p.y;
  p.z_ref = p.z;
  remap.clear();
  list_n = n;
  reindex();
  list_valid = true;
  ++stats.neighbour_rebuilds;
  stats.pairs_listed = pairs.size();
  n_active = pairs.size();
  rest_dirty = true;
  partition();
  find_wall_near(true);
}

void Engine::Impl::lose_unlisted_bonds(const std::vector<Pair>& carried,
                                       const std::vector<std::uint8_t>& used, const double* X,
                                       const double* Y, const double* Z) {
  for (std::size_t k = 0; k < carried.size(); ++k) {
    if (used[k] || !(carried[k].flags & kBonded)) continue;
    const std::int32_t a = carried[k].i, c = carried[k].j;
    broken.push_back(broken_bond(p.id[a], p.id[c], midpoint(X, Y, Z, a, c), time, steps,
                                 BondBreak::separation));
  }
}

void Engine::Impl::ensure_list() {
  if (!list_valid) rebuild(false);
}

void Engine::Impl::find_wall_near(bool clear_others) {
  walls.find_near(cfg.box, p, skin, clear_others);
}

}  // namespace entrain::dem
