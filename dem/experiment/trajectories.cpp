#include "dem/experiment/trajectories.hpp"

#include <fstream>

#include "dem/core/error.hpp"

namespace entrain::dem::experiment {

void write_trajectories_csv(const std::string& path, const std::vector<Trajectory>& tr) {
  std::ofstream f(path);
  if (!f) throw RuntimeError("trajectories: cannot write " + path);
  f.precision(9);
  f << "grain_id,t_s,x_m,y_m,z_m,speed_m_s\n";
  for (const Trajectory& t : tr)
    for (const TrajectoryPoint& p : t.points)
      f << t.grain_id << ',' << p.t_s << ',' << p.x_m << ',' << p.y_m << ',' << p.z_m << ','
        << p.speed_m_s << '\n';
  if (!f) throw RuntimeError("trajectories: write failed for " + path);
}

void write_trajectories_vtk(const std::string& path, const std::vector<Trajectory>& tr) {
  std::ofstream f(path);
  if (!f) throw RuntimeError("trajectories: cannot write " + path);
  f.precision(9);
  std::size_t npts = 0, nconn = 0;
  for (const Trajectory& t : tr) {
    npts += t.points.size();
    nconn += t.points.size() + 1;
  }
  f << "# vtk DataFile Version 3.0\nentrain take-off trajectories (colour: speed_m_s)\nASCII\n"
    << "DATASET POLYDATA\nPOINTS " << npts << " double\n";
  for (const Trajectory& t : tr)
    for (const TrajectoryPoint& p : t.points) f << p.x_m << ' ' << p.y_m << ' ' << p.z_m << '\n';
  f << "LINES " << tr.size() << ' ' << nconn << '\n';
  std::size_t k = 0;
  for (const Trajectory& t : tr) {
    f << t.points.size();
    for (std::size_t i = 0; i < t.points.size(); ++i) f << ' ' << k++;
    f << '\n';
  }
  f << "CELL_DATA " << tr.size() << "\nSCALARS grain_id double 1\nLOOKUP_TABLE default\n";
  for (const Trajectory& t : tr) f << t.grain_id << '\n';
  f << "POINT_DATA " << npts << "\nSCALARS speed_m_s double 1\nLOOKUP_TABLE default\n";
  for (const Trajectory& t : tr)
    for (const TrajectoryPoint& p : t.points) f << p.speed_m_s << '\n';
  if (!f) throw RuntimeError("trajectories: write failed for " + path);
}

}  // namespace entrain::dem::experiment
