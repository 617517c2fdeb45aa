// The wall pass and the near-wall lists (walls.hpp). Compiled with -ffp-contract=off, as every
// caller of the contact law (dem/CMakeLists.txt).
#include "dem/core/walls.hpp"

#include "dem/contact/geometry.hpp"
#include "dem/contact/normal.hpp"
#include "dem/contact/tangential.hpp"
#include "dem/core/parallel.hpp"

namespace entrain::dem {

void Walls::setup(const Box& b, std::size_t n) {
  Boundary f[6];
  face_boundaries(b, f);
  for (int w = 0; w < 6; ++w) {
    active[w] = f[w] == Boundary::wall;
    if (active[w]) hist[w].resize(n);
    else hist[w].clear();
  }
}

bool Walls::any() const {
  bool a = false;
  for (int w = 0; w < 6; ++w) a = a || active[w];
  return a;
}

void Walls::push_grain() {
  for (int w = 0; w < 6; ++w)
    if (active[w]) hist[w].emplace_back();
}

void Walls::compact(const std::vector<std::int64_t>& to) {
  for (int w = 0; w < 6; ++w)
    if (active[w]) dem::compact(hist[w], to);
}

void Walls::permute(const std::vector<std::int32_t>& perm) {
  for (int w = 0; w < 6; ++w)
    if (active[w]) dem::permute(hist[w], perm);
}

void Walls::find_near(const Box& b, const Grains& g, double skin, bool clear_others) {
  const std::size_t n = g.size();
  for (int w = 0; w < 6; ++w) {
    near[w].clear();
    if (!active[w]) continue;
    const int axis = w / 2;
    const double s = (w & 1) ? 1.0 : -1.0;
    const double plane = face_plane(b, w);
    const double* ref = axis == 0 ? g.x_ref.data() : axis == 1 ? g.y_ref.data() : g.z_ref.data();
    WallHist* H = hist[w].data();
    for (std::size_t i = 0; i < n; ++i) {
      if (s * (plane - ref[i]) - g.radius[i] <= skin)
        near[w].push_back(static_cast<std::int32_t>(i));
      else if (clear_others)
        H[i] = WallHist{};
    }
  }
  near_valid = true;
}

namespace {

/// Face w's contacts: the contact law with the wall as partner (normal fixed along the axis,
/// so the history needs no rotation).
template <bool ROT, bool FRIC>
void wall_pass(Walls& walls, Grains& p, const Box& b, const WallPassSettings& st, int w) {
  // Face w: axis w/2, lower (even) or upper (odd). n points from the grain to the wall.
  const int axis = w / 2;
  const double plane = face_plane(b, w);
  const double s = (w & 1) ? 1.0 : -1.0;
  const double* pos = axis == 0 ? p.x.data() : axis == 1 ? p.y.data() : p.z.data();
  const contact::LawConstants& law = st.law;
  const double dt = st.dt_s;
  WallHist* H = walls.hist[w].data();
  // Only the grains near the wall; every grain when that list is stale, and with the
  // reference kernel, against which the kernel tests check the list bit for bit.
  const bool near = walls.near_valid && !st.every_grain;
  const std::int32_t* G = walls.near[w].data();
  const std::size_t n = near ? walls.near[w].size() : p.size();
  const int T = st.threads;
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = near ? static_cast<std::size_t>(G[k]) : k;
    const double gap = s * (plane - pos[i]);  // centre to wall along n
    const double delta = p.radius[i] - gap;
    WallHist& hw = H[i];
    if (delta <= 0.0 || (p.frozen[i] && !st.frozen_too)) {
      hw = WallHist{};
      continue;
    }
    double n3[3] = {0.0, 0.0, 0.0};
    n3[axis] = s;
    const double nx = n3[0], ny = n3[1], nz = n3[2];
    const double a = p.radius[i] - delta;  // arm to the contact point
    double vrx, vry, vrz;
    contact::wall_contact_velocity<ROT>(p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i], a,
                                        nx, ny, nz, vrx, vry, vrz);
    const double vn = contact::normal_velocity(vrx, vry, vrz, nx, ny, nz);
    const contact::ContactStiffness ks = contact::wall_stiffness(p.radius[i], p.mass[i],
                                                                 st.youngs_modulus_Pa);
    const contact::Coefficients c = contact::coefficients(law, ks.kn, ks.sq);
    const double Fn = contact::normal_force(c.kn, c.cn, delta, vn);
    double ftx = 0.0, fty = 0.0, ftz = 0.0;
    if (FRIC) {
      double hx = hw.hx, hy = hw.hy, hz = hw.hz, vtx, vty, vtz;
      contact::advance_spring<false>(hx, hy, hz, vrx, vry, vrz, vn, nx, ny, nz, dt, vtx, vty, vtz);
      contact::tangential_force(c.ks, c.cs, contact::coulomb_limit(law.mu, Fn), hx, hy, hz, vtx,
                                vty, vtz, ftx, fty, ftz);
      hw.hx = hx;
      hw.hy = hy;
      hw.hz = hz;
    }
    hw.fn = Fn;
    double Fx, Fy, Fz;
    contact::force_on_i(Fn, nx, ny, nz, ftx, fty, ftz, Fx, Fy, Fz);
    p.fx[i] += Fx;
    p.fy[i] += Fy;
    p.fz[i] += Fz;
    if (ROT && FRIC) {
      double cx, cy, cz;
      contact::torque_direction(nx, ny, nz, ftx, fty, ftz, cx, cy, cz);
      p.tx[i] += a * cx;
      p.ty[i] += a * cy;
      p.tz[i] += a * cz;
    }
  }
}

}  // namespace

void wall_forces(Walls& walls, Grains& g, const Box& b, const WallPassSettings& s) {
  for (int w = 0; w < 6; ++w) {
    if (!walls.active[w]) continue;
    if (s.rotation && s.friction) wall_pass<true, true>(walls, g, b, s, w);
    else if (s.friction) wall_pass<false, true>(walls, g, b, s, w);
    else if (s.rotation) wall_pass<true, false>(walls, g, b, s, w);
    else wall_pass<false, false>(walls, g, b, s, w);
  }
}

}  // namespace entrain::dem
