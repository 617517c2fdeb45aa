#include "dem/io/output.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace entrain::dem {

void write_vtk(const Engine& e, const std::string& path, VtkLines lines) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw RuntimeError("cannot open " + path + " for writing");
  const ParticleStore& p = e.particles();
  const std::size_t n = p.size();
  std::vector<ContactInfo> cs;
  if (lines != VtkLines::none) {
    for (const ContactInfo& c : e.contacts())
      if (lines == VtkLines::contacts || c.bonded) cs.push_back(c);
  }
  const Box& b = e.config().box;
  const double Lx = b.hi.x - b.lo.x, Ly = b.hi.y - b.lo.y;
  const bool px = b.x_lo == Boundary::periodic, py = b.y_lo == Boundary::periodic;
  // Points: grains, then one partner image per line.
  std::fprintf(f, "# vtk DataFile Version 3.0\nentrain-dem t=%.9g s step=%lld\nASCII\nDATASET POLYDATA\n",
               e.time_s(), static_cast<long long>(e.step_count()));
  std::fprintf(f, "POINTS %zu double\n", n + cs.size());
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%.9g %.9g %.9g\n", p.x[i], p.y[i], p.z[i]);
  for (const ContactInfo& c : cs) {
    const std::size_t a = c.index_a, q = c.index_b;
    double dx = p.x[q] - p.x[a], dy = p.y[q] - p.y[a];
    if (px) dx -= Lx * std::nearbyint(dx / Lx);
    if (py) dy -= Ly * std::nearbyint(dy / Ly);
    std::fprintf(f, "%.9g %.9g %.9g\n", p.x[a] + dx, p.y[a] + dy, p.z[q]);
  }
  std::fprintf(f, "VERTICES %zu %zu\n", n, 2 * n);
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "1 %zu\n", i);
  if (!cs.empty()) {
    std::fprintf(f, "LINES %zu %zu\n", cs.size(), 3 * cs.size());
    for (std::size_t k = 0; k < cs.size(); ++k) std::fprintf(f, "2 %zu %zu\n", cs[k].index_a, n + k);
  }
  std::fprintf(f, "POINT_DATA %zu\n", n + cs.size());
  std::fprintf(f, "SCALARS radius_m double 1\nLOOKUP_TABLE default\n");
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%.9g\n", p.radius[i]);
  for (const ContactInfo& c : cs) std::fprintf(f, "%.9g\n", p.radius[c.index_b]);
  std::fprintf(f, "SCALARS id double 1\nLOOKUP_TABLE default\n");
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%llu\n", static_cast<unsigned long long>(p.id[i]));
  for (const ContactInfo& c : cs) std::fprintf(f, "%llu\n", static_cast<unsigned long long>(c.id_b));
  std::fprintf(f, "SCALARS frozen int 1\nLOOKUP_TABLE default\n");
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%d\n", p.frozen[i]);
  for (const ContactInfo& c : cs) std::fprintf(f, "%d\n", p.frozen[c.index_b]);
  std::fprintf(f, "VECTORS velocity_m_s double\n");
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%.9g %.9g %.9g\n", p.vx[i], p.vy[i], p.vz[i]);
  for (const ContactInfo& c : cs)
    std::fprintf(f, "%.9g %.9g %.9g\n", p.vx[c.index_b], p.vy[c.index_b], p.vz[c.index_b]);
  std::fprintf(f, "VECTORS angular_velocity_rad_s double\n");
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%.9g %.9g %.9g\n", p.wx[i], p.wy[i], p.wz[i]);
  for (const ContactInfo& c : cs)
    std::fprintf(f, "%.9g %.9g %.9g\n", p.wx[c.index_b], p.wy[c.index_b], p.wz[c.index_b]);
  if (!cs.empty()) {
    std::fprintf(f, "CELL_DATA %zu\n", n + cs.size());
    std::fprintf(f, "SCALARS normal_force_N double 1\nLOOKUP_TABLE default\n");
    for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "0\n");
    for (const ContactInfo& c : cs) std::fprintf(f, "%.9g\n", c.normal_force_N);
    std::fprintf(f, "SCALARS bonded int 1\nLOOKUP_TABLE default\n");
    for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "0\n");
    for (const ContactInfo& c : cs) std::fprintf(f, "%d\n", c.bonded ? 1 : 0);
  }
  const bool bad = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || bad) throw RuntimeError("write failed: " + path);
}

Summary summarize(const Engine& e) {
  Summary s;
  s.step = e.step_count();
  s.time_s = e.time_s();
  s.grains = e.size();
  s.kinetic_energy_J = e.translational_energy_J();
  s.rotational_energy_J = e.rotational_energy_J();
  s.elastic_energy_J = e.elastic_energy_J();
  s.potential_energy_J = e.potential_energy_J();
  s.max_speed_m_s = e.max_speed_m_s();
  s.contacts = e.contact_count();
  s.bonds = e.config().effects.bonds ? e.bond_count() : 0;
  s.broken_bonds = e.broken_bonds().size();
  s.neighbour_rebuilds = e.stats().neighbour_rebuilds;
  s.pairs_listed = e.stats().pairs_listed;
  return s;
}

nlohmann::json to_json(const Summary& s) {
  return {{"step", s.step},
          {"time_s", s.time_s},
          {"grains", s.grains},
          {"kinetic_energy_J", s.kinetic_energy_J},
          {"rotational_energy_J", s.rotational_energy_J},
          {"elastic_energy_J", s.elastic_energy_J},
          {"potential_energy_J", s.potential_energy_J},
          {"max_speed_m_s", s.max_speed_m_s},
          {"contacts", s.contacts},
          {"bonds", s.bonds},
          {"broken_bonds", s.broken_bonds},
          {"neighbour_rebuilds", s.neighbour_rebuilds},
          {"pairs_listed", s.pairs_listed}};
}

nlohmann::json to_json(const BrokenBond& b) {
  const char* mode = b.mode == BondBreak::tension      ? "tension"
                     : b.mode == BondBreak::shear      ? "shear"
                     : b.mode == BondBreak::separation ? "separation"
                                                       : "removal";
  return {{"id_a", b.id_a},
          {"id_b", b.id_b},
          {"position_m", {b.position_m.x, b.position_m.y, b.position_m.z}},
          {"time_s", b.time_s},
          {"step", b.step},
          {"mode", mode},
          {"force_N", b.force_N}};
}

SummaryCsv::SummaryCsv(const std::string& path) : f_(path), path_(path) {
  if (!f_) throw RuntimeError("cannot open " + path + " for writing");
  f_ << "step,time_s,grains,kinetic_energy_J,rotational_energy_J,elastic_energy_J,"
        "potential_energy_J,max_speed_m_s,contacts,bonds,broken_bonds,neighbour_rebuilds\n";
}

void SummaryCsv::add(const Summary& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%lld,%.9g,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%zu,%zu,%zu,%lld\n",
                static_cast<long long>(s.step), s.time_s, s.grains, s.kinetic_energy_J,
                s.rotational_energy_J, s.elastic_energy_J, s.potential_energy_J, s.max_speed_m_s,
                s.contacts, s.bonds, s.broken_bonds, static_cast<long long>(s.neighbour_rebuilds));
  f_ << buf;
  f_.flush();
  if (!f_) throw RuntimeError("write failed: " + path_);
}

}  // namespace entrain::dem
