// Queries between steps: contacts and wall contacts, bonds, energies, momentum, speeds, the
// pair-kernel choice. None re-orders grains (a stale list is rebuilt without sorting).
#include <algorithm>
#include <cmath>

#include "dem/contact/geometry.hpp"
#include "dem/contact/normal.hpp"
#include "dem/core/engine_impl.hpp"

namespace entrain::dem {

double Engine::Impl::pair_gap_overlap(std::size_t a, std::size_t b, double* n3) const {
  const Box& bx = cfg.box;
  double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
  const double dz = p.z[b] - p.z[a];
  if (bx.x_lo == Boundary::periodic) dx = contact::nearest_image(dx, bx.hi.x - bx.lo.x);
  if (bx.y_lo == Boundary::periodic) dy = contact::nearest_image(dy, bx.hi.y - bx.lo.y);
  const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (n3) {
    n3[0] = r > 0 ? dx / r : 0.0;
    n3[1] = r > 0 ? dy / r : 0.0;
    n3[2] = r > 0 ? dz / r : 1.0;
  }
  return p.radius[a] + p.radius[b] - r;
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
    c.tangential_spring_m = {q.hx, q.hy, q.hz};
    out.push_back(c);
  });
  return out;
}

std::vector<WallContactInfo> Engine::wall_contacts() const {
  std::vector<WallContactInfo> out;
  const Impl& m = *impl_;
  for_each_wall_overlap(m.walls, m.p, m.cfg.box, [&](int w, std::size_t i, double ov) {
    out.push_back({m.p.id[i], i, w, ov, m.walls.hist[w][i].fn});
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

void Engine::contact_counts(std::vector<std::uint32_t>& out) const {
  const Impl& m = *impl_;
  const std::size_t n = m.p.size();
  out.assign(n, 0u);
  const PairList& P = m.pairs;
  // The list numbers the grains as they are unless grains were removed since it was built.
  const bool same_order = m.remap.empty() && m.list_n == n;
  const std::int32_t* I = P.i.data();
  const std::int32_t* J = P.j.data();
  const double* FN = P.fn.data();
  std::uint32_t* c = out.data();
  if (same_order) {
    // Branch-free: about a third of the listed pairs are apart (the skin).
    for (std::size_t k = 0; k < P.size(); ++k) {
      const std::uint32_t touching = FN[k] != 0.0;
      c[I[k]] += touching;
      c[J[k]] += touching;
    }
  } else {
    for (std::size_t k = 0; k < P.size(); ++k) {
      const std::int64_t a = m.list_index(I[k]), b = m.list_index(J[k]);
      if (FN[k] == 0.0 || a < 0 || b < 0) continue;
      ++c[a];
      ++c[b];
    }
  }
  // Wall contacts: only the grains near each face can touch it (their lists match the grains
  // while the pair list does).
  for (int w = 0; w < 6; ++w) {
    if (!m.walls.active[w]) continue;
    const WallHist* h = m.walls.hist[w].data();
    const std::size_t nh = std::min(n, m.walls.hist[w].size());
    if (same_order && m.walls.near_valid) {
      for (const std::int32_t i : m.walls.near[w])
        if (static_cast<std::size_t>(i) < nh) c[i] += h[i].fn != 0.0;
    } else {
      for (std::size_t i = 0; i < nh; ++i) c[i] += h[i].fn != 0.0;
    }
  }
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
    e += contact::spring_energy_J(q.kn, inv_kstar, ov, q.hx, q.hy, q.hz);
  });
  for_each_wall_overlap(m.walls, m.p, m.cfg.box, [&](int w, std::size_t i, double ov) {
    if (ov <= 0.0) return;
    const double kn = contact::wall_normal_stiffness(m.p.radius[i], m.cfg.material.youngs_modulus_Pa);
    const WallHist& h = m.walls.hist[w][i];
    e += contact::spring_energy_J(kn, inv_kstar, ov, h.hx, h.hy, h.hz);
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

}  // namespace entrain::dem
