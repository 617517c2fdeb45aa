// DEM engine implementation. Hot paths: the pair kernel (compiled per effect combination), the
// half neighbour list (cell-sorted grains, skin, history stored with the pair) and the
// velocity-Verlet loops. See docs/physics.md for the contact law and docs/perf/dem.md for the
// performance design.
#include "dem/core/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <numeric>
#include <sstream>
#include <unordered_map>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/contact/bond.hpp"
#include "dem/contact/normal.hpp"
#include "dem/contact/tangential.hpp"
#include "dem/core/pair_pass.hpp"
#include "dem/core/state_io.hpp"

namespace entrain::dem {

namespace {

constexpr std::uint32_t kBonded = 1u;
/// Per-grain loops (kicks, drift, packing, walls) run threaded only above this many grains: a
/// parallel region costs microseconds, far more than these loops over a small system.
constexpr std::size_t kParallelMin = 4096;

/// One half-list entry; 64 bytes, one cache line. History (h, fn) lives with the pair.
struct alignas(64) Pair {
  std::int32_t i = 0, j = 0;
  std::uint32_t flags = 0;
  std::uint32_t pad = 0;
  double hx = 0.0, hy = 0.0, hz = 0.0;  ///< tangential spring displacement, m
  double fn = 0.0;                      ///< signed normal force of the last evaluation, N
  double kn = 0.0;                      ///< normal stiffness, N/m
  double sq = 0.0;                      ///< sqrt(m_eff k_n), kg/s
};
static_assert(sizeof(Pair) == 64, "Pair should stay a 64-byte record (state file layout)");

/// The half list as structure of arrays, so that the vectorised pair pass loads a block of pairs
/// with contiguous vector loads. Pair (above) is the record used by the rebuild, the queries and
/// the state file.
struct PairList {
  std::vector<std::int32_t> i, j;
  std::vector<std::uint32_t> flags;
  std::vector<double> hx, hy, hz;  ///< tangential spring displacement, m
  std::vector<double> fn;          ///< signed normal force of the last evaluation, N
  std::vector<double> kn;          ///< normal stiffness, N/m
  std::vector<double> sq;          ///< sqrt(m_eff k_n), kg/s

  std::size_t size() const { return i.size(); }
  Pair get(std::size_t k) const {
    Pair q;
    q.i = i[k];
    q.j = j[k];
    q.flags = flags[k];
    q.hx = hx[k];
    q.hy = hy[k];
    q.hz = hz[k];
    q.fn = fn[k];
    q.kn = kn[k];
    q.sq = sq[k];
    return q;
  }
  void assign(const std::vector<Pair>& v) {
    const std::size_t n = v.size();
    i.resize(n);
    j.resize(n);
    flags.resize(n);
    for (auto* a : {&hx, &hy, &hz, &fn, &kn, &sq}) a->resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      i[k] = v[k].i;
      j[k] = v[k].j;
      flags[k] = v[k].flags;
      hx[k] = v[k].hx;
      hy[k] = v[k].hy;
      hz[k] = v[k].hz;
      fn[k] = v[k].fn;
      kn[k] = v[k].kn;
      sq[k] = v[k].sq;
    }
  }
  std::vector<Pair> records() const {
    std::vector<Pair> v(size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = get(k);
    return v;
  }
  void clear_history() {
    for (auto* a : {&hx, &hy, &hz, &fn}) std::fill(a->begin(), a->end(), 0.0);
  }
};

/// Wall history per grain (only for faces with Boundary::wall).
struct WallHist {
  double hx = 0.0, hy = 0.0, hz = 0.0, fn = 0.0;
};

/// Forces accumulated by one thread over the index range [lo, hi).
/// Cache-line aligned storage: a grain's 8-double line of the force buffer or of the packed
/// state is then one cache line, which the vectorised pass loads and stores whole.
template <class T>
struct LineAllocator {
  using value_type = T;
  LineAllocator() = default;
  template <class U>
  LineAllocator(const LineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64)));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(64)); }
  template <class U>
  bool operator==(const LineAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const LineAllocator<U>&) const noexcept { return false; }
};
using LineVector = std::vector<double, LineAllocator<double>>;

struct ThreadBuf {
  LineVector f;  ///< 8 doubles per grain of [lo, hi): fx fy fz tx ty tz - -
  std::int32_t lo = 0, hi = 0;
  std::size_t pair_begin = 0, pair_end = 0;
  std::vector<BrokenBond> broken;
  LineVector scratch;  ///< the vectorised pass's per-block results and gathered rows
  std::vector<std::int32_t> iscratch;  ///< and its index rows
};

inline double wrap_delta(double d, double L, double halfL) {
  if (d > halfL) return d - L;
  if (d < -halfL) return d + L;
  return d;
}

// Face w of the box: axis w / 2, lower (even w) or upper (odd w) plane.
double face_plane(const Box& b, int w) {
  const bool upper = w & 1;
  switch (w / 2) {
    case 0: return upper ? b.hi.x : b.lo.x;
    case 1: return upper ? b.hi.y : b.lo.y;
    default: return upper ? b.hi.z : b.lo.z;
  }
}

}  // namespace

struct Engine::Impl {
  EngineConfig cfg;
  ParticleStore p;
  std::uint64_t next_id = 1;
  std::unordered_map<std::uint64_t, std::size_t> index;

  PairList pairs;
  std::vector<double> xr, yr, zr;  ///< positions at the last rebuild
  std::vector<WallHist> wall[6];   ///< per face, sized N when that face is a wall
  bool wall_active[6] = {false, false, false, false, false, false};
  /// Per wall face, the grains that can touch it before the next rebuild (find_wall_near).
  std::vector<std::int32_t> wall_near[6];
  bool wall_near_valid = false;

  // Index remapping from the pair-list numbering to the current numbering (removals); empty
  // when identity. -1 marks a removed grain.
  std::vector<std::int64_t> remap;
  std::size_t list_n = 0;  ///< number of grains when the list was built
  bool list_valid = false;
  bool forces_valid = false;

  double dt = 0.0, t_c = 0.0;
  bool dt_dirty = true;
  double skin = 0.0;
  double time = 0.0;
  std::int64_t steps = 0;
  std::vector<BrokenBond> broken;
  EngineStats stats;

  std::vector<std::shared_ptr<ExternalForce>> externals;
  std::vector<std::shared_ptr<StepObserver>> observers;
  std::vector<ThreadBuf> tbuf;
  PairKernel kernel = PairKernel::automatic;
  detail::PairIsa isa() const {
    switch (kernel) {
      case PairKernel::baseline: return detail::PairIsa::baseline;
      case PairKernel::avx2: return detail::PairIsa::avx2;
      case PairKernel::avx512: return detail::PairIsa::avx512;
      default: return detail::best_pair_isa();
    }
  }

  explicit Impl(const EngineConfig& c) : cfg(c) {
    validate_config(cfg);
    setup_walls();
  }

  void setup_walls() {
    const Boundary f[6] = {cfg.box.x_lo, cfg.box.x_hi, cfg.box.y_lo,
                           cfg.box.y_hi, cfg.box.z_lo, cfg.box.z_hi};
    for (int w = 0; w < 6; ++w) {
      wall_active[w] = f[w] == Boundary::wall;
      if (wall_active[w]) wall[w].resize(p.size());
      else wall[w].clear();
    }
  }

  int thread_count() const {
#ifdef _OPENMP
    return cfg.threads > 0 ? cfg.threads : omp_get_max_threads();
#else
    return 1;
#endif
  }

  // ---- grains ------------------------------------------------------------------------------
  std::size_t find(std::uint64_t id) const {
    auto it = index.find(id);
    if (it == index.end()) throw ConfigError("unknown grain id " + std::to_string(id));
    return it->second;
  }

  void invalidate() {
    list_valid = false;
    forces_valid = false;
    wall_near_valid = false;
  }

  std::uint64_t add(const GrainInit& g) {
    if (!(g.radius_m > 0.0) || !std::isfinite(g.radius_m) || g.radius_m > 1.0)
      throw ConfigError("grain radius_m must be in (0, 1], got " + std::to_string(g.radius_m));
    const Vec3 vals[3] = {g.position_m, g.velocity_m_s, g.angular_velocity_rad_s};
    for (const Vec3& v : vals)
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        throw ConfigError("grain position_m, velocity_m_s and angular_velocity_rad_s must be finite");
    std::uint64_t id = g.id;
    if (id == 0) id = next_id;
    if (index.count(id)) throw ConfigError("grain id " + std::to_string(id) + " is already used");
    next_id = std::max(next_id, id + 1);
    const double d = 2.0 * g.radius_m;
    const double m = cfg.material.density_kg_m3 * contact::kPi * d * d * d / 6.0;
    const double I = m * d * d / 10.0;  // solid sphere (Eq. 2)
    index[id] = p.size();
    p.id.push_back(id);
    p.radius.push_back(g.radius_m);
    p.mass.push_back(m);
    p.inv_mass.push_back(1.0 / m);
    p.inertia.push_back(I);
    p.inv_inertia.push_back(1.0 / I);
    p.x.push_back(g.position_m.x);
    p.y.push_back(g.position_m.y);
    p.z.push_back(g.position_m.z);
    const bool fr = g.frozen;
    p.vx.push_back(fr ? 0.0 : g.velocity_m_s.x);
    p.vy.push_back(fr ? 0.0 : g.velocity_m_s.y);
    p.vz.push_back(fr ? 0.0 : g.velocity_m_s.z);
    const bool rot = cfg.effects.rotation && !fr;
    p.wx.push_back(rot ? g.angular_velocity_rad_s.x : 0.0);
    p.wy.push_back(rot ? g.angular_velocity_rad_s.y : 0.0);
    p.wz.push_back(rot ? g.angular_velocity_rad_s.z : 0.0);
    for (auto* f : {&p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz}) f->push_back(0.0);
    p.frozen.push_back(fr ? 1 : 0);
    xr.push_back(g.position_m.x);
    yr.push_back(g.position_m.y);
    zr.push_back(g.position_m.z);
    for (int w = 0; w < 6; ++w)
      if (wall_active[w]) wall[w].emplace_back();
    invalidate();
    dt_dirty = true;
    return id;
  }

  template <class T>
  static void compact(std::vector<T>& v, const std::vector<std::int64_t>& to) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (to[i] >= 0) v[k++] = v[i];
    v.resize(k);
  }

  void remove(const std::vector<std::uint64_t>& ids) {
    if (ids.empty()) return;
    const std::size_t n = p.size();
    std::vector<std::int64_t> to(n, 0);
    for (std::uint64_t id : ids) to[find(id)] = -1;
    std::int64_t k = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (to[i] >= 0) to[i] = k++;
    // Bonds of removed grains are broken (separation).
    if (cfg.effects.bonds) {
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const Pair q = pairs.get(k);
        if (!(q.flags & kBonded)) continue;
        const std::int64_t a = list_index(q.i), b = list_index(q.j);
        if (a < 0 || b < 0) continue;
        if (to[a] >= 0 && to[b] >= 0) continue;
        BrokenBond bb;
        bb.id_a = p.id[a];
        bb.id_b = p.id[b];
        bb.position_m = {0.5 * (p.x[a] + p.x[b]), 0.5 * (p.y[a] + p.y[b]), 0.5 * (p.z[a] + p.z[b])};
        bb.time_s = time;
        bb.step = steps;
        bb.mode = BondBreak::separation;
        broken.push_back(bb);
      }
    }
    // Compose the list->current map with this removal.
    if (remap.empty()) {
      remap.resize(list_n);
      std::iota(remap.begin(), remap.end(), 0);
    }
    for (auto& r : remap)
      if (r >= 0) r = (static_cast<std::size_t>(r) < n) ? to[r] : -1;
    compact(p.id, to);
    compact(p.radius, to);
    compact(p.mass, to);
    compact(p.inv_mass, to);
    compact(p.inertia, to);
    compact(p.inv_inertia, to);
    for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy,
                    &p.fz, &p.tx, &p.ty, &p.tz, &xr, &yr, &zr})
      compact(*v, to);
    compact(p.frozen, to);
    for (int w = 0; w < 6; ++w)
      if (wall_active[w]) compact(wall[w], to);
    index.clear();
    for (std::size_t i = 0; i < p.size(); ++i) index[p.id[i]] = i;
    invalidate();
    dt_dirty = true;
  }

  /// Current index of a pair-list index (-1 if removed or beyond).
  std::int64_t list_index(std::int32_t k) const {
    if (remap.empty()) return static_cast<std::size_t>(k) < p.size() ? k : -1;
    return static_cast<std::size_t>(k) < remap.size() ? remap[k] : -1;
  }

  // ---- time step ---------------------------------------------------------------------------
  void update_dt() {
    const Material& m = cfg.material;
    double worst = std::numeric_limits<double>::infinity();  // min of m_eff / k_n
    bool any_wall = false;
    for (int w = 0; w < 6; ++w) any_wall = any_wall || wall_active[w];
    for (std::size_t i = 0; i < p.size(); ++i) {
      // Grain with an equal grain: m/2 over pi d E / 4; with a wall: m over pi d E / 4. The
      // mixed pairs (harmonic-mean k_n) lie between these for one material.
      const double k = contact::wall_normal_stiffness(p.radius[i], m.youngs_modulus_Pa);
      worst = std::min(worst, 0.5 * p.mass[i] / k);
      if (any_wall) worst = std::min(worst, p.mass[i] / k);
    }
    // An emptied engine keeps its last contact time, so time still advances by the last step
    // (a wind run that strips the whole bed runs to its end instead of standing at dt = 0).
    if (p.size()) t_c = contact::kPi * std::sqrt(worst);
    const TimeStepRule& r = cfg.time_step;
    if (r.dt_s > 0.0) {
      if (!r.force && t_c > 0.0 && r.dt_s > TimeStepRule::max_fraction * t_c * (1.0 + 1e-12)) {
        std::ostringstream s;
        s << "time_step.dt_s = " << r.dt_s << " s exceeds the stable bound "
          << TimeStepRule::max_fraction << " t_c = " << TimeStepRule::max_fraction * t_c
          << " s (t_c = pi sqrt(m_eff/k_n) = " << t_c
          << " s for the stiffest, lightest pair); lower it or set time_step.force";
        throw ConfigError(s.str());
      }
      dt = r.dt_s;
    } else {
      dt = r.fraction * t_c;
    }
    dt_dirty = false;
  }

  // ---- neighbour list ----------------------------------------------------------------------
  /// Builds the half list. sort: re-sort grains by cell and wrap periodic positions (the step's
  /// rebuild); without it (queries after grains were added, removed or moved between steps) the
  /// grain order and positions are left as the caller set them.
  void rebuild(bool sort = true) {
    const std::size_t n = p.size();
    const Box& b = cfg.box;
    const bool per[3] = {b.x_lo == Boundary::periodic, b.y_lo == Boundary::periodic, false};
    const double lo[3] = {b.lo.x, b.lo.y, b.lo.z}, hi[3] = {b.hi.x, b.hi.y, b.hi.z};
    double L[3];
    for (int a = 0; a < 3; ++a) L[a] = hi[a] - lo[a];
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

    // Wrap periodic axes into [lo, hi).
    double* pos[3] = {p.x.data(), p.y.data(), p.z.data()};
    std::vector<double> wrapped[2];
    if (!sort) {
      for (int a = 0; a < 2; ++a) {
        wrapped[a].assign(pos[a], pos[a] + n);
        pos[a] = wrapped[a].data();
      }
    }
    for (int a = 0; a < 2; ++a) {
      if (!per[a]) continue;
      for (std::size_t i = 0; i < n; ++i) {
        double& v = pos[a][i];
        if (v < lo[a] || v >= hi[a]) {
          v -= L[a] * std::floor((v - lo[a]) / L[a]);
          if (v >= hi[a]) v -= L[a];  // rounding
        }
      }
    }

    // Cells of side >= cut, linear index (iz * ny + iy) * nx + ix: periodic partners lie within
    // the same z-layers, which keeps the index spread of each thread's pairs small.
    // A box much larger than the grains (open boundaries, a few grains) would need a huge grid:
    // cap the cell count at max(4096, 4 N) by enlarging the cells (grains outside the box are
    // clamped into the border cells, which stays correct).
    int nc[3];
    double inv_cell[3];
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
      nc[a] = std::max(1, static_cast<int>(std::floor(L[a] / side)));
      inv_cell[a] = nc[a] / L[a];
    }
    const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
    std::vector<std::int32_t> cell_of(n);
    std::vector<std::int32_t> count(ncell + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      int c[3];
      for (int a = 0; a < 3; ++a) {
        int k = static_cast<int>(std::floor((pos[a][i] - lo[a]) * inv_cell[a]));
        c[a] = std::min(std::max(k, 0), nc[a] - 1);
      }
      cell_of[i] = (c[2] * nc[1] + c[1]) * nc[0] + c[0];
      ++count[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) count[c + 1] += count[c];
    std::vector<std::int32_t> perm(n);  // perm[new] = old
    std::vector<std::int32_t> members;   // grains by cell (new indices), for the stencil loop
    {
      std::vector<std::int32_t> fill(count.begin(), count.end() - 1);
      for (std::size_t i = 0; i < n; ++i) perm[fill[cell_of[i]]++] = static_cast<std::int32_t>(i);
      if (!sort) {
        members = perm;
        std::iota(perm.begin(), perm.end(), 0);
      }
    }
    std::vector<std::int32_t> inv(n);
    for (std::size_t k = 0; k < n; ++k) inv[perm[k]] = static_cast<std::int32_t>(k);

    // Old pairs that carry state, keyed by (new i, new j) with i < j.
    struct Old {
      std::uint64_t key;
      Pair q;
    };
    std::vector<Old> old;
    old.reserve(pairs.size());
    const bool bonds_on = cfg.effects.bonds;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const Pair q = pairs.get(k);
      const bool state = (q.flags & kBonded) || q.hx != 0.0 || q.hy != 0.0 || q.hz != 0.0 ||
                         q.fn != 0.0;
      if (!state) continue;
      const std::int64_t a = list_index(q.i), c = list_index(q.j);
      if (a < 0 || c < 0) continue;  // removal already reported its bonds
      std::int32_t ni = inv[a], nj = inv[c];
      if (ni > nj) std::swap(ni, nj);
      Old o{(static_cast<std::uint64_t>(ni) << 32) | static_cast<std::uint32_t>(nj), q};
      o.q.i = ni;
      o.q.j = nj;
      old.push_back(o);
    }
    std::sort(old.begin(), old.end(), [](const Old& u, const Old& v) { return u.key < v.key; });
    std::vector<std::uint8_t> used(old.size(), 0);

    // Permute grain arrays into cell order.
    auto apply = [&](auto& v) {
      if (!sort) return;
      using T = typename std::decay_t<decltype(v)>::value_type;
      std::vector<T> t(n);
      for (std::size_t k = 0; k < n; ++k) t[k] = v[perm[k]];
      v.swap(t);
    };
    apply(p.id);
    apply(p.radius);
    apply(p.mass);
    apply(p.inv_mass);
    apply(p.inertia);
    apply(p.inv_inertia);
    apply(p.x);
    apply(p.y);
    apply(p.z);
    apply(p.vx);
    apply(p.vy);
    apply(p.vz);
    apply(p.wx);
    apply(p.wy);
    apply(p.wz);
    apply(p.fx);
    apply(p.fy);
    apply(p.fz);
    apply(p.tx);
    apply(p.ty);
    apply(p.tz);
    apply(p.frozen);
    for (int w = 0; w < 6; ++w)
      if (wall_active[w]) apply(wall[w]);
    std::vector<std::int32_t> cell_sorted(n);
    for (std::size_t k = 0; k < n; ++k) cell_sorted[k] = cell_of[perm[k]];

    // Neighbour cells: 27-stencil, wrapped on periodic axes, clipped otherwise, deduplicated
    // (small periodic boxes have fewer than 3 cells along an axis).
    const double E = cfg.material.youngs_modulus_Pa;
    const double halfL[2] = {0.5 * L[0], 0.5 * L[1]};
    std::vector<Pair> fresh;
    fresh.reserve(pairs.size() + n);
    std::vector<std::int32_t> nb;
    const double* X = sort ? p.x.data() : pos[0];
    const double* Y = sort ? p.y.data() : pos[1];
    const double* Z = p.z.data();
    const double* R = p.radius.data();
    if (sort) {
      members.resize(n);
      std::iota(members.begin(), members.end(), 0);
    }
    // Grains are visited in index order, so the stateful old pairs of grain i are the run of
    // `old` from the cursor on (keys i << 32 | j), and each grain's pairs form one segment of
    // `fresh`, sorted by j on its own: the same half list, ordered by (i, j), as one global sort.
    // Sorted grains (members[m] == m) skip whole cells below i; the stencil is recomputed only
    // when the cell changes (grains are in cell order).
    std::size_t oc = 0;  // first old pair with key >= i << 32
    int stencil_of = -1;
    for (std::size_t i = 0; i < n; ++i) {
      const int c = cell_sorted[i];
      if (c != stencil_of) {
        stencil_of = c;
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
      const std::int32_t si = static_cast<std::int32_t>(i);
      const double xi = X[i], yi = Y[i], zi = Z[i], ri = R[i], mi = p.mass[i];
      const std::size_t seg = fresh.size();
      for (int cc : nb) {
        std::int32_t m0 = count[cc];
        const std::int32_t m1 = count[cc + 1];
        if (sort) {
          if (m1 <= si + 1) continue;
          m0 = std::max(m0, si + 1);
        }
        for (std::int32_t m = m0; m < m1; ++m) {
          const std::int32_t j = members[m];
          if (j <= si) continue;
          double dx = X[j] - xi, dy = Y[j] - yi, dz = Z[j] - zi;
          if (per[0]) dx = wrap_delta(dx, L[0], halfL[0]);
          if (per[1]) dy = wrap_delta(dy, L[1], halfL[1]);
          const double rc = ri + R[j] + skin;
          if (dx * dx + dy * dy + dz * dz >= rc * rc) continue;
          Pair q;
          q.i = si;
          q.j = j;
          q.kn = contact::pair_normal_stiffness(ri, R[j], E);
          q.sq = std::sqrt(contact::effective_mass(mi, p.mass[j]) * q.kn);
          fresh.push_back(q);
        }
      }
      std::sort(fresh.begin() + static_cast<std::ptrdiff_t>(seg), fresh.end(),
                [](const Pair& u, const Pair& v) { return u.j < v.j; });
      const std::uint64_t key_i = static_cast<std::uint64_t>(i) << 32;
      while (oc < old.size() && old[oc].key < key_i) ++oc;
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
    if (bonds_on) {
      for (std::size_t k = 0; k < old.size(); ++k) {
        if (used[k] || !(old[k].q.flags & kBonded)) continue;
        const std::int32_t a = old[k].q.i, c = old[k].q.j;
        BrokenBond bb;
        bb.id_a = p.id[a];
        bb.id_b = p.id[c];
        bb.position_m = {0.5 * (X[a] + X[c]), 0.5 * (Y[a] + Y[c]), 0.5 * (Z[a] + Z[c])};
        bb.time_s = time;
        bb.step = steps;
        bb.mode = BondBreak::separation;
        broken.push_back(bb);
      }
    }
    pairs.assign(fresh);
    xr = p.x;
    yr = p.y;
    zr = p.z;
    remap.clear();
    list_n = n;
    index.clear();
    for (std::size_t i = 0; i < n; ++i) index[p.id[i]] = i;
    list_valid = true;
    ++stats.neighbour_rebuilds;
    stats.pairs_listed = pairs.size();
    partition();
    find_wall_near(true);
  }

  /// Grains whose surface lay within one skin of wall face w at the last rebuild (positions
  /// xr, yr, zr). A grain moves less than skin / 2 from there before the next rebuild, so no
  /// other grain can touch the wall, and the wall pass visits these only: the bottom layer of a
  /// bed instead of every grain. clear_others: zero the others' wall history, which is what the
  /// pass over every grain would do for a grain apart from the wall (at a rebuild; a restored
  /// state has it zero already).
  void find_wall_near(bool clear_others) {
    const std::size_t n = p.size();
    for (int w = 0; w < 6; ++w) {
      wall_near[w].clear();
      if (!wall_active[w]) continue;
      const int axis = w / 2;
      const double s = (w & 1) ? 1.0 : -1.0;
      const double plane = face_plane(cfg.box, w);
      const double* ref = axis == 0 ? xr.data() : axis == 1 ? yr.data() : zr.data();
      WallHist* H = wall[w].data();
      for (std::size_t i = 0; i < n; ++i) {
        if (s * (plane - ref[i]) - p.radius[i] <= skin)
          wall_near[w].push_back(static_cast<std::int32_t>(i));
        else if (clear_others)
          H[i] = WallHist{};
      }
    }
    wall_near_valid = true;
  }

  void partition() {
    const int T = thread_count();
    tbuf.resize(T);
    const std::size_t np = pairs.size();
    for (int t = 0; t < T; ++t) {
      ThreadBuf& tb = tbuf[t];
      tb.pair_begin = np * t / T;
      tb.pair_end = np * (t + 1) / T;
      std::int32_t lo = std::numeric_limits<std::int32_t>::max(), hi = 0;
      for (std::size_t k = tb.pair_begin; k < tb.pair_end; ++k) {
        lo = std::min(lo, pairs.i[k]);
        hi = std::max(hi, pairs.j[k] + 1);
      }
      if (lo > hi) lo = hi = 0;
      tb.lo = lo;
      tb.hi = hi;
      tb.f.assign(8 * static_cast<std::size_t>(hi - lo), 0.0);
    }
  }

  // ---- forces ------------------------------------------------------------------------------
  struct KernelOut {
    double* f;         // 8 doubles per grain: fx fy fz tx ty tz - -
    std::int32_t off;  // index offset of the buffer
    std::vector<BrokenBond>* broken;
  };

  // Grain state packed for the pair kernel: the kernel touches a partner j through 1.5 cache
  // lines (x y z r | vx vy vz wx wy wz - -) instead of ten separate arrays.
  LineVector pk_a, pk_b;

  void pack() {
    const std::size_t n = p.size();
    pk_a.resize(4 * n);
    pk_b.resize(8 * n);
    double* __restrict a = pk_a.data();
    double* __restrict b = pk_b.data();
    const int T = static_cast<int>(tbuf.size());
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      a[4 * i + 0] = p.x[i];
      a[4 * i + 1] = p.y[i];
      a[4 * i + 2] = p.z[i];
      a[4 * i + 3] = p.radius[i];
      b[8 * i + 0] = p.vx[i];
      b[8 * i + 1] = p.vy[i];
      b[8 * i + 2] = p.vz[i];
      b[8 * i + 3] = p.wx[i];
      b[8 * i + 4] = p.wy[i];
      b[8 * i + 5] = p.wz[i];
      b[8 * i + 6] = 0.0;
      b[8 * i + 7] = 0.0;
    }
  }

  template <bool ROT, bool FRIC, bool BOND>
  void pair_kernel(std::size_t kb, std::size_t ke, const KernelOut& o) {
    const Box& b = cfg.box;
    const bool perx = b.x_lo == Boundary::periodic, pery = b.y_lo == Boundary::periodic;
    const double Lx = b.hi.x - b.lo.x, Ly = b.hi.y - b.lo.y;
    const double hLx = perx ? 0.5 * Lx : std::numeric_limits<double>::infinity();
    const double hLy = pery ? 0.5 * Ly : std::numeric_limits<double>::infinity();
    const Material& m = cfg.material;
    const double two_bn = 2.0 * m.damping_normal;
    const double inv_kstar = 1.0 / m.stiffness_ratio;
    const double two_bs_sqrt = 2.0 * m.damping_tangential * std::sqrt(inv_kstar);
    const double mu = m.friction;
    const double Fphi = cfg.bond_strength_N;
    const double h = dt;
    const double* __restrict A = pk_a.data();
    const double* __restrict B = pk_b.data();
    double* __restrict F = o.f - 8 * static_cast<std::ptrdiff_t>(o.off);
    PairList& P = pairs;
    // The list is sorted by i: grain i's force and torque are summed in registers over its run
    // of pairs and written once (halves the read-modify-write traffic of the scatter).
    std::int32_t cur = -1;
    double ax = 0.0, ay = 0.0, az = 0.0, bx = 0.0, by = 0.0, bz = 0.0;
    auto flush = [&] {
      if (cur < 0) return;
      double* __restrict fc = F + 8 * static_cast<std::ptrdiff_t>(cur);
      fc[0] += ax;
      fc[1] += ay;
      fc[2] += az;
      fc[3] += bx;
      fc[4] += by;
      fc[5] += bz;
      ax = ay = az = bx = by = bz = 0.0;
    };
    for (std::size_t k = kb; k < ke; ++k) {
      struct {
        std::uint32_t& flags;
        double &hx, &hy, &hz, &fn;
        const double kn, sq;
      } q{P.flags[k], P.hx[k], P.hy[k], P.hz[k], P.fn[k], P.kn[k], P.sq[k]};
      const std::int32_t i = P.i[k], j = P.j[k];
      if (i != cur) {
        flush();
        cur = i;
      }
      const double* __restrict ai4 = A + 4 * static_cast<std::ptrdiff_t>(i);
      const double* __restrict aj4 = A + 4 * static_cast<std::ptrdiff_t>(j);
      double dx = aj4[0] - ai4[0], dy = aj4[1] - ai4[1];
      const double dz = aj4[2] - ai4[2];
      if (dx > hLx) dx -= Lx; else if (dx < -hLx) dx += Lx;
      if (dy > hLy) dy -= Ly; else if (dy < -hLy) dy += Ly;
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double Ri = ai4[3], Rj = aj4[3];
      const double rs = Ri + Rj;
      bool bonded = BOND && (q.flags & kBonded);
      if (r2 >= rs * rs && !bonded) {
        // Apart: forget the history (written only when there is one, to keep lines clean).
        if (q.fn != 0.0 || q.hx != 0.0 || q.hy != 0.0 || q.hz != 0.0) q.hx = q.hy = q.hz = q.fn = 0.0;
        continue;
      }
      const double r = std::sqrt(r2);
      const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
      const double nx = r > 0.0 ? dx * inv_r : 0.0, ny = r > 0.0 ? dy * inv_r : 0.0,
                   nz = r > 0.0 ? dz * inv_r : 1.0;  // n points from i to j
      const double delta = rs - r;
      const double ai = Ri - 0.5 * delta, aj = Rj - 0.5 * delta;  // arms to contact point
      const double* __restrict bi = B + 8 * static_cast<std::ptrdiff_t>(i);
      const double* __restrict bj = B + 8 * static_cast<std::ptrdiff_t>(j);
      double vrx = bi[0] - bj[0], vry = bi[1] - bj[1], vrz = bi[2] - bj[2];
      if (ROT) {
        // (a_i w_i + a_j w_j) x n: surface velocities at the contact point.
        const double sx = ai * bi[3] + aj * bj[3], sy = ai * bi[4] + aj * bj[4],
                     sz = ai * bi[5] + aj * bj[5];
        vrx += sy * nz - sz * ny;
        vry += sz * nx - sx * nz;
        vrz += sx * ny - sy * nx;
      }
      const double vn = vrx * nx + vry * ny + vrz * nz;  // d(delta)/dt
      const double cn = two_bn * q.sq;
      double Fn = q.kn * delta + cn * vn;
      double ftx = 0.0, fty = 0.0, ftz = 0.0;
      if (FRIC || BOND) {
        const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
        double hx = q.hx, hy = q.hy, hz = q.hz;
        contact::rotate_history(hx, hy, hz, nx, ny, nz);
        hx += vtx * h;
        hy += vty * h;
        hz += vtz * h;
        const double ks = q.kn * inv_kstar;
        const double cs = two_bs_sqrt * q.sq;
        if (BOND && bonded) {
          double fb = 0.0;
          const double shear2 = ks * ks * (hx * hx + hy * hy + hz * hz);
          const contact::BondCheck c = contact::check_bond(-q.kn * delta, shear2, Fphi, fb);
          if (c != contact::BondCheck::intact) {
            BrokenBond bb;
            bb.id_a = p.id[i];
            bb.id_b = p.id[j];
            bb.position_m = {ai4[0] + ai * nx, ai4[1] + ai * ny, ai4[2] + ai * nz};
            bb.time_s = time;
            bb.step = steps;
            bb.mode = c == contact::BondCheck::tension ? BondBreak::tension : BondBreak::shear;
            bb.force_N = fb;
            o.broken->push_back(bb);
            q.flags &= ~kBonded;
            bonded = false;
            if (delta < 0.0) {
              q.hx = q.hy = q.hz = q.fn = 0.0;
              continue;
            }
          }
        }
        if (bonded) {
          ftx = -ks * hx - cs * vtx;
          fty = -ks * hy - cs * vty;
          ftz = -ks * hz - cs * vtz;
        } else if (FRIC) {
          contact::tangential_force(ks, cs, mu * std::fabs(Fn), hx, hy, hz, vtx, vty, vtz, ftx,
                                    fty, ftz);
        } else {
          hx = hy = hz = 0.0;
        }
        q.hx = hx;
        q.hy = hy;
        q.hz = hz;
      }
      q.fn = Fn;
      // Force on i: -Fn n + Ft; on j the opposite.
      const double Fx = -Fn * nx + ftx, Fy = -Fn * ny + fty, Fz = -Fn * nz + ftz;
      double* __restrict fj = F + 8 * static_cast<std::ptrdiff_t>(j);
      ax += Fx;
      ay += Fy;
      az += Fz;
      fj[0] -= Fx;
      fj[1] -= Fy;
      fj[2] -= Fz;
      if (ROT && (FRIC || BOND)) {
        // M = r x F_s with r = a n for i and -a n for j (force -F_s): both a (n x F_s).
        const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
        bx += ai * cx;
        by += ai * cy;
        bz += ai * cz;
        fj[3] += aj * cx;
        fj[4] += aj * cy;
        fj[5] += aj * cz;
      }
    }
    flush();
  }

  /// Pairs per block of the vectorised pass: the block's results (9 doubles a pair) stay in L1.
  static constexpr std::size_t kBlock = 128;
  static_assert(kBlock % 8 == 0 && kBlock <= detail::kMaxPassBlock, "the pass's groups of 8");

  /// The same as pair_kernel<ROT, FRIC, false>, by blocks of pairs: the vectorised pass
  /// (pair_pass.hpp) gathers, computes and scatters to grains in list order with grain i's run
  /// summed first, exactly as pair_kernel sums (bit-identical results).
  template <bool ROT, bool FRIC>
  void pair_kernel_simd(std::size_t kb, std::size_t ke, const KernelOut& o, detail::PairPassFn pass,
                        double* scratch, std::int32_t* iscratch) {
    const Box& b = cfg.box;
    const bool perx = b.x_lo == Boundary::periodic, pery = b.y_lo == Boundary::periodic;
    const Material& m = cfg.material;
    detail::PairPassArgs a;
    a.A = pk_a.data();
    a.B = pk_b.data();
    a.Lx = b.hi.x - b.lo.x;
    a.Ly = b.hi.y - b.lo.y;
    a.hLx = perx ? 0.5 * a.Lx : std::numeric_limits<double>::infinity();
    a.hLy = pery ? 0.5 * a.Ly : std::numeric_limits<double>::infinity();
    a.two_bn = 2.0 * m.damping_normal;
    a.inv_kstar = 1.0 / m.stiffness_ratio;
    a.two_bs_sqrt = 2.0 * m.damping_tangential * std::sqrt(a.inv_kstar);
    a.mu = m.friction;
    a.dt = dt;
    double* const out[9] = {scratch,          scratch + kBlock,     scratch + 2 * kBlock,
                            scratch + 3 * kBlock, scratch + 4 * kBlock, scratch + 5 * kBlock,
                            scratch + 6 * kBlock, scratch + 7 * kBlock, scratch + 8 * kBlock};
    a.fx = out[0];
    a.fy = out[1];
    a.fz = out[2];
    a.tix = out[3];
    a.tiy = out[4];
    a.tiz = out[5];
    a.tjx = out[6];
    a.tjy = out[7];
    a.tjz = out[8];
    a.G = scratch + 9 * kBlock;
    a.Gi = iscratch;
    a.gs = kBlock;
    a.F = o.f - 8 * static_cast<std::ptrdiff_t>(o.off);
    detail::PairPassArgs::Run run;
    a.run = &run;
    for (std::size_t k0 = kb; k0 < ke; k0 += kBlock) {
      a.I = pairs.i.data() + k0;
      a.J = pairs.j.data() + k0;
      a.HX = pairs.hx.data() + k0;
      a.HY = pairs.hy.data() + k0;
      a.HZ = pairs.hz.data() + k0;
      a.FN = pairs.fn.data() + k0;
      a.KN = pairs.kn.data() + k0;
      a.SQ = pairs.sq.data() + k0;
      a.n = std::min(kBlock, ke - k0);
      pass(a);
    }
    detail::flush_run(run, a.F);
  }

  template <bool ROT, bool FRIC>
  void wall_kernel(int w) {
    // Face w: axis w/2, lower (even) or upper (odd). nw points from the grain to the wall.
    const int axis = w / 2;
    const bool upper = w & 1;
    const double plane = face_plane(cfg.box, w);
    const double s = upper ? 1.0 : -1.0;
    const double* pos = axis == 0 ? p.x.data() : axis == 1 ? p.y.data() : p.z.data();
    const Material& m = cfg.material;
    const double two_bn = 2.0 * m.damping_normal;
    const double inv_kstar = 1.0 / m.stiffness_ratio;
    const double two_bs_sqrt = 2.0 * m.damping_tangential * std::sqrt(inv_kstar);
    const double E = m.youngs_modulus_Pa;
    WallHist* H = wall[w].data();
    // Only the grains near the wall (find_wall_near); every grain when that list is stale, and
    // with the reference kernel, against which the kernel tests check the list bit for bit.
    const bool near = wall_near_valid && kernel != PairKernel::scalar;
    const std::int32_t* G = wall_near[w].data();
    const std::size_t n = near ? wall_near[w].size() : p.size();
    const int T = static_cast<int>(tbuf.size());
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = near ? static_cast<std::size_t>(G[k]) : k;
      const double gap = s * (plane - pos[i]);  // centre to wall along nw
      const double delta = p.radius[i] - gap;
      WallHist& hw = H[i];
      if (delta <= 0.0 || p.frozen[i]) {
        hw = WallHist{};
        continue;
      }
      double n3[3] = {0.0, 0.0, 0.0};
      n3[axis] = s;
      const double nx = n3[0], ny = n3[1], nz = n3[2];
      const double a = p.radius[i] - delta;  // arm to the contact point
      double vrx = p.vx[i], vry = p.vy[i], vrz = p.vz[i];
      if (ROT) {
        vrx += a * (p.wy[i] * nz - p.wz[i] * ny);
        vry += a * (p.wz[i] * nx - p.wx[i] * nz);
        vrz += a * (p.wx[i] * ny - p.wy[i] * nx);
      }
      const double vn = vrx * nx + vry * ny + vrz * nz;
      const double kn = contact::wall_normal_stiffness(p.radius[i], E);
      const double sq = std::sqrt(p.mass[i] * kn);
      const double Fn = kn * delta + two_bn * sq * vn;
      double ftx = 0.0, fty = 0.0, ftz = 0.0;
      if (FRIC) {
        const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
        double hx = hw.hx + vtx * dt, hy = hw.hy + vty * dt, hz = hw.hz + vtz * dt;
        // The wall normal is fixed: h stays in plane without rotation.
        contact::tangential_force(kn * inv_kstar, two_bs_sqrt * sq, m.friction * std::fabs(Fn),
                                  hx, hy, hz, vtx, vty, vtz, ftx, fty, ftz);
        hw.hx = hx;
        hw.hy = hy;
        hw.hz = hz;
      }
      hw.fn = Fn;
      p.fx[i] += -Fn * nx + ftx;
      p.fy[i] += -Fn * ny + fty;
      p.fz[i] += -Fn * nz + ftz;
      if (ROT && FRIC) {
        p.tx[i] += a * (ny * ftz - nz * fty);
        p.ty[i] += a * (nz * ftx - nx * ftz);
        p.tz[i] += a * (nx * fty - ny * ftx);
      }
    }
  }

  template <bool ROT, bool FRIC, bool BOND>
  void contact_forces() {
    const std::size_t n = p.size();
    const int T = static_cast<int>(tbuf.size());
    // Bonded scenes (a different scene class) keep the scalar kernel.
    const detail::PairPassFn pass =
        BOND || kernel == PairKernel::scalar ? nullptr : detail::pair_pass(isa(), ROT, FRIC);
    pack();
#pragma omp parallel num_threads(T) if (T > 1)
    {
#ifdef _OPENMP
      const int t = omp_get_thread_num();
#else
      const int t = 0;
#endif
      ThreadBuf& tb = tbuf[t];
      // tb.f is all zeros here: partition() fills it so, and the reduction below zeroes each
      // line it has read (while the line is in cache, instead of a second pass over it).
      tb.broken.clear();
      KernelOut o{tb.f.data(), tb.lo, &tb.broken};
      if (pass) {
        tb.scratch.resize((9 + detail::kPassRows) * kBlock);
        tb.iscratch.resize(detail::kPassIndexRows * kBlock);
        pair_kernel_simd<ROT, FRIC>(tb.pair_begin, tb.pair_end, o, pass, tb.scratch.data(),
                                    tb.iscratch.data());
      } else {
        pair_kernel<ROT, FRIC, BOND>(tb.pair_begin, tb.pair_end, o);
      }
#pragma omp barrier
      // Reduce: each grain sums the buffers of the threads whose range covers it, in thread
      // order (deterministic for a given thread count).
#pragma omp for schedule(static)
      for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(n); ++ii) {
        const auto i = static_cast<std::int32_t>(ii);
        double s[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        for (int u = 0; u < T; ++u) {
          ThreadBuf& b = tbuf[u];
          if (i < b.lo || i >= b.hi) continue;
          double* f = b.f.data() + 8 * static_cast<std::size_t>(i - b.lo);
          for (int c = 0; c < 6; ++c) s[c] += f[c];
          for (int c = 0; c < 8; ++c) f[c] = 0.0;
        }
        p.fx[i] = s[0];
        p.fy[i] = s[1];
        p.fz[i] = s[2];
        p.tx[i] = s[3];
        p.ty[i] = s[4];
        p.tz[i] = s[5];
      }
    }
    for (const ThreadBuf& tb : tbuf) broken.insert(broken.end(), tb.broken.begin(), tb.broken.end());
  }

  void compute_forces() {
    const Effects& e = cfg.effects;
    const int code = (e.rotation ? 4 : 0) | (e.friction ? 2 : 0) | (e.bonds ? 1 : 0);
    switch (code) {
      case 0: contact_forces<false, false, false>(); break;
      case 1: contact_forces<false, false, true>(); break;
      case 2: contact_forces<false, true, false>(); break;
      case 3: contact_forces<false, true, true>(); break;
      case 4: contact_forces<true, false, false>(); break;
      case 5: contact_forces<true, false, true>(); break;
      case 6: contact_forces<true, true, false>(); break;
      default: contact_forces<true, true, true>(); break;
    }
    for (int w = 0; w < 6; ++w) {
      if (!wall_active[w]) continue;
      if (e.rotation && e.friction) wall_kernel<true, true>(w);
      else if (e.friction) wall_kernel<false, true>(w);
      else if (e.rotation) wall_kernel<true, false>(w);
      else wall_kernel<false, false>(w);
    }
    if (e.gravity) {
      const Vec3 g = cfg.gravity_m_s2;
      const std::size_t n = p.size();
      const int T = static_cast<int>(tbuf.size());
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
      for (std::size_t i = 0; i < n; ++i) {
        p.fx[i] += p.mass[i] * g.x;
        p.fy[i] += p.mass[i] * g.y;
        p.fz[i] += p.mass[i] * g.z;
      }
    }
    if (e.external_forces && !externals.empty()) {
      ForceView v;
      v.n = p.size();
      v.time_s = time + dt;
      v.id = p.id.data();
      v.radius = p.radius.data();
      v.mass = p.mass.data();
      v.x = p.x.data();
      v.y = p.y.data();
      v.z = p.z.data();
      v.vx = p.vx.data();
      v.vy = p.vy.data();
      v.vz = p.vz.data();
      v.wx = p.wx.data();
      v.wy = p.wy.data();
      v.wz = p.wz.data();
      v.frozen = p.frozen.data();
      v.fx = p.fx.data();
      v.fy = p.fy.data();
      v.fz = p.fz.data();
      v.tx = p.tx.data();
      v.ty = p.ty.data();
      v.tz = p.tz.data();
      for (auto& f : externals) f->add_forces(v);
    }
    forces_valid = true;
  }

  // ---- integration -------------------------------------------------------------------------
  template <bool ROT>
  void kick() {
    const double h = 0.5 * dt;
    const std::size_t n = p.size();
    double* __restrict vx = p.vx.data();
    double* __restrict vy = p.vy.data();
    double* __restrict vz = p.vz.data();
    const double* __restrict fx = p.fx.data();
    const double* __restrict fy = p.fy.data();
    const double* __restrict fz = p.fz.data();
    const double* __restrict im = p.inv_mass.data();
    const std::uint8_t* __restrict fr = p.frozen.data();
    const int T = static_cast<int>(tbuf.size());
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      const double s = fr[i] ? 0.0 : h * im[i];
      vx[i] += s * fx[i];
      vy[i] += s * fy[i];
      vz[i] += s * fz[i];
    }
    if (ROT) {
      double* __restrict wx = p.wx.data();
      double* __restrict wy = p.wy.data();
      double* __restrict wz = p.wz.data();
      const double* __restrict tx = p.tx.data();
      const double* __restrict ty = p.ty.data();
      const double* __restrict tz = p.tz.data();
      const double* __restrict iI = p.inv_inertia.data();
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
      for (std::size_t i = 0; i < n; ++i) {
        const double s = fr[i] ? 0.0 : h * iI[i];
        wx[i] += s * tx[i];
        wy[i] += s * ty[i];
        wz[i] += s * tz[i];
      }
    }
  }

  /// x += v dt; returns max |x - x_ref|^2 and sets the max per-step displacement.
  double drift(double& max_step2) {
    const std::size_t n = p.size();
    double* __restrict x = p.x.data();
    double* __restrict y = p.y.data();
    double* __restrict z = p.z.data();
    const double* __restrict vx = p.vx.data();
    const double* __restrict vy = p.vy.data();
    const double* __restrict vz = p.vz.data();
    const double* __restrict rx = xr.data();
    const double* __restrict ry = yr.data();
    const double* __restrict rz = zr.data();
    double m2 = 0.0, v2max = 0.0;
    const int T = static_cast<int>(tbuf.size());
    const double h = dt;
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin) reduction(max : m2, v2max)
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += vx[i] * h;
      y[i] += vy[i] * h;
      z[i] += vz[i] * h;
      const double ex = x[i] - rx[i], ey = y[i] - ry[i], ez = z[i] - rz[i];
      m2 = std::max(m2, ex * ex + ey * ey + ez * ez);
      v2max = std::max(v2max, vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    }
    max_step2 = v2max * dt * dt;
    reflect();
    return m2;
  }

  void reflect() {
    const Boundary f[6] = {cfg.box.x_lo, cfg.box.x_hi, cfg.box.y_lo,
                           cfg.box.y_hi, cfg.box.z_lo, cfg.box.z_hi};
    for (int w = 0; w < 6; ++w) {
      if (f[w] != Boundary::reflect) continue;
      const int axis = w / 2;
      const bool upper = w & 1;
      double* pos = axis == 0 ? p.x.data() : axis == 1 ? p.y.data() : p.z.data();
      double* vel = axis == 0 ? p.vx.data() : axis == 1 ? p.vy.data() : p.vz.data();
      const double plane = face_plane(cfg.box, w);
      // The grain surface reflects at the plane: centre mirrored about plane -/+ r.
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        if (upper) {
          const double lim = plane - r;
          if (pos[i] > lim) {
            pos[i] = 2.0 * lim - pos[i];
            if (vel[i] > 0.0) vel[i] = -vel[i];
          }
        } else {
          const double lim = plane + r;
          if (pos[i] < lim) {
            pos[i] = 2.0 * lim - pos[i];
            if (vel[i] < 0.0) vel[i] = -vel[i];
          }
        }
      }
    }
  }

  void prepare() {
    if (dt_dirty) update_dt();
    if (!list_valid) rebuild();
    if (!forces_valid) compute_forces();
  }

  void step() {
    prepare();
    if (p.size() == 0) {
      time += dt;
      ++steps;
      return;
    }
    const bool rot = cfg.effects.rotation;
    if (rot) kick<true>(); else kick<false>();
    double step2 = 0.0;
    const double m2 = drift(step2);
    stats.max_displacement_per_step_m = std::sqrt(step2);
    if (!std::isfinite(m2) || !std::isfinite(step2))
      throw RuntimeError("non-finite grain position at step " + std::to_string(steps + 1) +
                         " (t = " + std::to_string(time) + " s)");
    const bool outran = step2 > skin * skin;
    if (m2 > 0.25 * skin * skin) rebuild();
    compute_forces();
    if (rot) kick<true>(); else kick<false>();
    time += dt;
    ++steps;
    if (outran) {
      // Find the culprit for the message.
      std::size_t worst = 0;
      double best = -1.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
        if (v2 > best) {
          best = v2;
          worst = i;
        }
      }
      std::ostringstream s;
      s << "grain " << p.id[worst] << " moved " << std::sqrt(step2) << " m in step " << steps
        << ", more than the neighbour skin " << skin
        << " m: contacts may be missed; lower the time step or raise skin_m";
      throw RuntimeError(s.str());
    }
    for (auto& o : observers) o->after_step(*owner);
  }

  Engine* owner = nullptr;

  /// Queries between steps need a list that matches the grains; build one without re-sorting.
  void ensure_list() {
    if (!list_valid) rebuild(false);
  }

  // ---- queries -----------------------------------------------------------------------------
  template <class F>
  void for_each_listed_pair(F&& f) const {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const Pair q = pairs.get(k);
      const std::int64_t a = list_index(q.i), b = list_index(q.j);
      if (a < 0 || b < 0) continue;
      f(q, static_cast<std::size_t>(a), static_cast<std::size_t>(b));
    }
  }

  double pair_gap_overlap(std::size_t a, std::size_t b, double* n3) const {
    const Box& bx = cfg.box;
    double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
    const double dz = p.z[b] - p.z[a];
    if (bx.x_lo == Boundary::periodic) {
      const double L = bx.hi.x - bx.lo.x;
      dx -= L * std::nearbyint(dx / L);
    }
    if (bx.y_lo == Boundary::periodic) {
      const double L = bx.hi.y - bx.lo.y;
      dy -= L * std::nearbyint(dy / L);
    }
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (n3) {
      n3[0] = r > 0 ? dx / r : 0.0;
      n3[1] = r > 0 ? dy / r : 0.0;
      n3[2] = r > 0 ? dz / r : 1.0;
    }
    return p.radius[a] + p.radius[b] - r;
  }
};

// ---- Engine ----------------------------------------------------------------------------------

Engine::Engine(const EngineConfig& cfg) : impl_(std::make_unique<Impl>(cfg)) { impl_->owner = this; }
Engine::~Engine() = default;
Engine::Engine(Engine&& o) noexcept : impl_(std::move(o.impl_)) {
  if (impl_) impl_->owner = this;
}
Engine& Engine::operator=(Engine&& o) noexcept {
  impl_ = std::move(o.impl_);
  if (impl_) impl_->owner = this;
  return *this;
}

std::uint64_t Engine::add_grain(const GrainInit& g) { return impl_->add(g); }
void Engine::remove_grain(std::uint64_t id) { impl_->remove({id}); }
void Engine::remove_grains(const std::vector<std::uint64_t>& ids) { impl_->remove(ids); }
bool Engine::contains(std::uint64_t id) const { return impl_->index.count(id) != 0; }
std::size_t Engine::index_of(std::uint64_t id) const { return impl_->find(id); }

void Engine::set_frozen(std::uint64_t id, bool frozen) {
  const std::size_t i = impl_->find(id);
  auto& p = impl_->p;
  p.frozen[i] = frozen ? 1 : 0;
  if (frozen) p.vx[i] = p.vy[i] = p.vz[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0.0;
}

void Engine::set_position(std::uint64_t id, Vec3 v) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw ConfigError("set_position: position_m must be finite");
  const std::size_t i = impl_->find(id);
  impl_->p.x[i] = v.x;
  impl_->p.y[i] = v.y;
  impl_->p.z[i] = v.z;
  impl_->invalidate();
}

void Engine::set_velocity(std::uint64_t id, Vec3 v) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw ConfigError("set_velocity: velocity_m_s must be finite");
  const std::size_t i = impl_->find(id);
  auto& p = impl_->p;
  if (p.frozen[i]) return;
  p.vx[i] = v.x;
  p.vy[i] = v.y;
  p.vz[i] = v.z;
}

void Engine::set_angular_velocity(std::uint64_t id, Vec3 w) {
  if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z))
    throw ConfigError("set_angular_velocity: angular_velocity_rad_s must be finite");
  const std::size_t i = impl_->find(id);
  auto& p = impl_->p;
  if (p.frozen[i] || !impl_->cfg.effects.rotation) return;
  p.wx[i] = w.x;
  p.wy[i] = w.y;
  p.wz[i] = w.z;
}

void Engine::zero_velocities() {
  auto& p = impl_->p;
  for (auto* v : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) std::fill(v->begin(), v->end(), 0.0);
}

double Engine::relax_overlaps(double max_fraction, int max_iterations) {
  if (!(max_fraction > 0.0) || max_fraction > 1.0)
    throw ConfigError("relax_overlaps: max_overlap_fraction must be in (0, 1]");
  if (max_iterations < 1) throw ConfigError("relax_overlaps: max_iterations must be >= 1");
  Impl& m = *impl_;
  auto& p = m.p;
  double worst = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    if (m.dt_dirty) m.update_dt();
    m.rebuild(false);
    worst = 0.0;
    std::vector<double> dx(p.size(), 0.0), dy(p.size(), 0.0), dz(p.size(), 0.0);
    for (std::size_t k = 0; k < m.pairs.size(); ++k) {
      const Pair q = m.pairs.get(k);
      double n3[3];
      const double ov = m.pair_gap_overlap(q.i, q.j, n3);
      const double dmin = 2.0 * std::min(p.radius[q.i], p.radius[q.j]);
      worst = std::max(worst, ov / dmin);
      if (ov <= max_fraction * dmin) continue;
      // Move each free grain by half the excess (all of it if the partner is frozen); the
      // Jacobi sweep may under-correct clusters, hence the iterations.
      const double excess = ov - 0.5 * max_fraction * dmin;
      const bool fi = p.frozen[q.i], fj = p.frozen[q.j];
      if (fi && fj) continue;
      const double si = fi ? 0.0 : (fj ? 1.0 : 0.5), sj = fj ? 0.0 : (fi ? 1.0 : 0.5);
      dx[q.i] -= si * excess * n3[0];
      dy[q.i] -= si * excess * n3[1];
      dz[q.i] -= si * excess * n3[2];
      dx[q.j] += sj * excess * n3[0];
      dy[q.j] += sj * excess * n3[1];
      dz[q.j] += sj * excess * n3[2];
    }
    if (worst <= max_fraction) break;
    // Half steps: a grain pushed by several partners at once would overshoot with full ones.
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += 0.5 * dx[i];
      p.y[i] += 0.5 * dy[i];
      p.z[i] += 0.5 * dz[i];
    }
  }
  m.pairs.clear_history();
  m.invalidate();
  return worst;
}

const ParticleStore& Engine::particles() const { return impl_->p; }
std::size_t Engine::size() const { return impl_->p.size(); }

void Engine::add_external_force(std::shared_ptr<ExternalForce> f) {
  if (!f) throw ConfigError("add_external_force: null hook");
  impl_->externals.push_back(std::move(f));
}
void Engine::clear_external_forces() { impl_->externals.clear(); }
void Engine::add_observer(std::shared_ptr<StepObserver> o) {
  if (!o) throw ConfigError("add_observer: null observer");
  impl_->observers.push_back(std::move(o));
}
void Engine::clear_observers() { impl_->observers.clear(); }

void Engine::step() { impl_->step(); }
void Engine::run(std::int64_t n) {
  if (n < 0) throw ConfigError("run: steps must be >= 0, got " + std::to_string(n));
  for (std::int64_t k = 0; k < n; ++k) impl_->step();
}
double Engine::time_s() const { return impl_->time; }
std::int64_t Engine::step_count() const { return impl_->steps; }
double Engine::dt_s() const {
  if (impl_->dt_dirty) impl_->update_dt();
  return impl_->dt;
}
double Engine::contact_time_s() const {
  if (impl_->dt_dirty) impl_->update_dt();
  return impl_->t_c;
}
const EngineConfig& Engine::config() const { return impl_->cfg; }

void Engine::set_effects(const Effects& e) {
  Impl& m = *impl_;
  const bool bonds_off = m.cfg.effects.bonds && !e.bonds;
  m.cfg.effects = e;
  if (!e.rotation)
    for (auto* v : {&m.p.wx, &m.p.wy, &m.p.wz}) std::fill(v->begin(), v->end(), 0.0);
  if (bonds_off)
    for (auto& f : m.pairs.flags) f &= ~kBonded;
  m.forces_valid = false;
}

void Engine::set_gravity(Vec3 g) {
  EngineConfig c = impl_->cfg;
  c.gravity_m_s2 = g;
  validate_config(c);
  impl_->cfg.gravity_m_s2 = g;
  impl_->forces_valid = false;
}

void Engine::set_time_step(const TimeStepRule& r) {
  EngineConfig c = impl_->cfg;
  c.time_step = r;
  validate_config(c);
  impl_->cfg.time_step = r;
  impl_->dt_dirty = true;
}

std::vector<ContactInfo> Engine::contacts() const {
  impl_->ensure_list();
  std::vector<ContactInfo> out;
  impl_->for_each_listed_pair([&](const Pair& q, std::size_t a, std::size_t b) {
    const double ov = impl_->pair_gap_overlap(a, b, nullptr);
    const bool bonded = (q.flags & kBonded) != 0;
    if (ov < 0.0 && !bonded) return;
    ContactInfo c;
    c.id_a = impl_->p.id[a];
    c.id_b = impl_->p.id[b];
    c.index_a = a;
    c.index_b = b;
    c.overlap_m = ov;
    c.normal_force_N = q.fn;
    c.bonded = bonded;
    out.push_back(c);
  });
  return out;
}

// Calls f(face, grain, overlap) for every grain touching (overlap >= 0) an active wall face.
// (Templated on the engine's private state so the type is deduced, not named.)
template <class State, class F>
void for_each_wall_overlap(const State& m, F&& f) {
  for (int w = 0; w < 6; ++w) {
    if (!m.wall_active[w]) continue;
    const int axis = w / 2;
    const bool upper = w & 1;
    const Box& b = m.cfg.box;
    const double plane = face_plane(b, w);
    const double* pos = axis == 0 ? m.p.x.data() : axis == 1 ? m.p.y.data() : m.p.z.data();
    for (std::size_t i = 0; i < m.p.size(); ++i) {
      const double gap = upper ? plane - pos[i] : pos[i] - plane;
      const double ov = m.p.radius[i] - gap;
      if (ov >= 0.0) f(w, i, ov);
    }
  }
}

std::vector<WallContactInfo> Engine::wall_contacts() const {
  std::vector<WallContactInfo> out;
  const Impl& m = *impl_;
  for_each_wall_overlap(m, [&](int w, std::size_t i, double ov) {
    out.push_back({m.p.id[i], i, w, ov, m.wall[w][i].fn});
  });
  return out;
}

std::size_t Engine::contact_count() const {
  impl_->ensure_list();
  std::size_t c = 0;
  impl_->for_each_listed_pair([&](const Pair& q, std::size_t a, std::size_t b) {
    if ((q.flags & kBonded) || impl_->pair_gap_overlap(a, b, nullptr) >= 0.0) ++c;
  });
  return c;
}

std::size_t Engine::form_bonds() {
  return form_bonds([](std::uint64_t, std::uint64_t) { return true; });
}

std::size_t Engine::form_bonds(const std::function<bool(std::uint64_t, std::uint64_t)>& choose) {
  Impl& m = *impl_;
  if (!m.cfg.effects.bonds)
    throw ConfigError("form_bonds: effects.bonds is off; switch it on to form bonds");
  if (m.dt_dirty) m.update_dt();
  m.ensure_list();
  std::size_t made = 0;
  for (std::size_t k = 0; k < m.pairs.size(); ++k) {
    const std::int32_t a = m.pairs.i[k], b = m.pairs.j[k];
    if (m.pairs.flags[k] & kBonded) continue;
    if (m.pair_gap_overlap(a, b, nullptr) < 0.0) continue;
    if (!choose(m.p.id[a], m.p.id[b])) continue;
    m.pairs.flags[k] |= kBonded;
    ++made;
  }
  return made;
}

void Engine::set_bond_strength(double F) {
  EngineConfig c = impl_->cfg;
  c.bond_strength_N = F;
  validate_config(c);
  impl_->cfg.bond_strength_N = F;
}

std::size_t Engine::bond_count() const {
  impl_->ensure_list();
  std::size_t c = 0;
  impl_->for_each_listed_pair([&](const Pair& q, std::size_t, std::size_t) {
    if (q.flags & kBonded) ++c;
  });
  return c;
}

const std::vector<BrokenBond>& Engine::broken_bonds() const { return impl_->broken; }
void Engine::clear_broken_bonds() { impl_->broken.clear(); }

double Engine::translational_energy_J() const {
  const auto& p = impl_->p;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return e;
}

double Engine::rotational_energy_J() const {
  const auto& p = impl_->p;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  return e;
}

double Engine::kinetic_energy_J() const { return translational_energy_J() + rotational_energy_J(); }

double Engine::elastic_energy_J() const {
  impl_->ensure_list();
  const Impl& m = *impl_;
  const double inv_kstar = 1.0 / m.cfg.material.stiffness_ratio;
  double e = 0.0;
  m.for_each_listed_pair([&](const Pair& q, std::size_t a, std::size_t b) {
    const double ov = m.pair_gap_overlap(a, b, nullptr);
    if (ov < 0.0 && !(q.flags & kBonded)) return;
    e += 0.5 * q.kn * ov * ov +
         0.5 * q.kn * inv_kstar * (q.hx * q.hx + q.hy * q.hy + q.hz * q.hz);
  });
  for_each_wall_overlap(m, [&](int w, std::size_t i, double ov) {
    if (ov <= 0.0) return;
    const double kn = contact::wall_normal_stiffness(m.p.radius[i], m.cfg.material.youngs_modulus_Pa);
    const WallHist& h = m.wall[w][i];
    e += 0.5 * kn * ov * ov + 0.5 * kn * inv_kstar * (h.hx * h.hx + h.hy * h.hy + h.hz * h.hz);
  });
  return e;
}

double Engine::potential_energy_J() const {
  const auto& p = impl_->p;
  const Vec3 g = impl_->cfg.gravity_m_s2;
  if (!impl_->cfg.effects.gravity) return 0.0;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e -= p.mass[i] * (g.x * p.x[i] + g.y * p.y[i] + g.z * p.z[i]);
  return e;
}

Vec3 Engine::momentum_kg_m_s() const {
  const auto& p = impl_->p;
  Vec3 s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.x += p.mass[i] * p.vx[i];
    s.y += p.mass[i] * p.vy[i];
    s.z += p.mass[i] * p.vz[i];
  }
  return s;
}

double Engine::max_speed_m_s() const {
  const auto& p = impl_->p;
  double v2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return std::sqrt(v2);
}

const EngineStats& Engine::stats() const { return impl_->stats; }

bool Engine::set_pair_kernel(PairKernel k) {
  switch (k) {
    case PairKernel::baseline:
    case PairKernel::avx2:
    case PairKernel::avx512: {
      const auto isa = k == PairKernel::baseline ? detail::PairIsa::baseline
                       : k == PairKernel::avx2   ? detail::PairIsa::avx2
                                                 : detail::PairIsa::avx512;
      if (!detail::pair_pass(isa, false, false)) return false;
      break;
    }
    default: break;
  }
  impl_->kernel = k;
  return true;
}

std::string Engine::pair_kernel_name() const {
  if (impl_->cfg.effects.bonds || impl_->kernel == PairKernel::scalar) return "scalar";
  return detail::pair_isa_name(impl_->isa());
}

// ---- state file ------------------------------------------------------------------------------

namespace {
constexpr char kMagic[16] = {'E', 'N', 'T', 'R', 'A', 'I', 'N', '-', 'D', 'E', 'M', '-', 'S', 'T', '1', '\n'};
}

void Engine::save_state(const std::string& path) const {
  const Impl& m = *impl_;
  StateWriter w(path);
  w.bytes(kMagic, sizeof kMagic);
  const EngineConfig& c = m.cfg;
  w.pod(c.material);
  w.pod(c.box);
  w.pod(c.effects);
  w.pod(c.time_step.fraction);
  w.pod(c.time_step.dt_s);
  w.pod(c.time_step.force);
  w.pod(c.gravity_m_s2);
  w.pod(c.bond_strength_N);
  w.pod(c.skin_m);
  w.pod(c.threads);
  w.pod(m.next_id);
  const auto& p = m.p;
  w.vec(p.id);
  for (const auto* v : {&p.radius, &p.mass, &p.inv_mass, &p.inertia, &p.inv_inertia, &p.x, &p.y,
                        &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz,
                        &p.tx, &p.ty, &p.tz, &m.xr, &m.yr, &m.zr})
    w.vec(*v);
  w.vec(p.frozen);
  w.vec(m.pairs.records());
  for (int k = 0; k < 6; ++k) w.vec(m.wall[k]);
  w.vec(m.remap);
  w.pod(m.list_n);
  w.pod(m.list_valid);
  w.pod(m.forces_valid);
  w.pod(m.dt);
  w.pod(m.t_c);
  w.pod(m.dt_dirty);
  w.pod(m.skin);
  w.pod(m.time);
  w.pod(m.steps);
  w.vec(m.broken);
  w.pod(m.stats);
  w.finish();
}

Engine Engine::load_state(const std::string& path) {
  StateReader r(path);
  char magic[sizeof kMagic];
  r.bytes(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw RuntimeError(path + ": not an entrain DEM state file (bad magic)");
  EngineConfig c;
  r.pod(c.material);
  r.pod(c.box);
  r.pod(c.effects);
  r.pod(c.time_step.fraction);
  r.pod(c.time_step.dt_s);
  r.pod(c.time_step.force);
  r.pod(c.gravity_m_s2);
  r.pod(c.bond_strength_N);
  r.pod(c.skin_m);
  r.pod(c.threads);
  try {
    validate_config(c);
  } catch (const ConfigError& e) {
    throw RuntimeError(path + ": corrupt state file (" + e.what() + ")");
  }
  Engine eng(c);
  Impl& m = *eng.impl_;
  r.pod(m.next_id);
  auto& p = m.p;
  r.vec(p.id);
  for (auto* v : {&p.radius, &p.mass, &p.inv_mass, &p.inertia, &p.inv_inertia, &p.x, &p.y, &p.z,
                  &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty,
                  &p.tz, &m.xr, &m.yr, &m.zr})
    r.vec(*v);
  r.vec(p.frozen);
  {
    std::vector<Pair> recs;
    r.vec(recs);
    m.pairs.assign(recs);
  }
  for (int k = 0; k < 6; ++k) r.vec(m.wall[k]);
  r.vec(m.remap);
  r.pod(m.list_n);
  r.pod(m.list_valid);
  r.pod(m.forces_valid);
  r.pod(m.dt);
  r.pod(m.t_c);
  r.pod(m.dt_dirty);
  r.pod(m.skin);
  r.pod(m.time);
  r.pod(m.steps);
  r.vec(m.broken);
  r.pod(m.stats);
  r.finish();
  const std::size_t n = p.id.size();
  for (const auto* v : {&p.radius, &p.mass, &p.x, &p.tz, &m.zr})
    if (v->size() != n) throw RuntimeError(path + ": corrupt state file (array sizes differ)");
  for (std::size_t k = 0; k < m.pairs.size(); ++k)
    if (const Pair q = m.pairs.get(k); q.i < 0 || q.j < 0 || static_cast<std::size_t>(std::max(q.i, q.j)) >= std::max(n, m.list_n))
      throw RuntimeError(path + ": corrupt state file (pair index out of range)");
  for (int k = 0; k < 6; ++k)
    if (m.wall_active[k] && m.wall[k].size() != n)
      throw RuntimeError(path + ": corrupt state file (wall history size)");
  for (std::size_t i = 0; i < n; ++i) m.index[p.id[i]] = i;
  if (m.list_valid) {
    m.partition();
    m.find_wall_near(false);
  }
  return eng;
}

}  // namespace entrain::dem
