// Trajectories of entrained grains from rest to take-off (the seed's Fig. 5): CSV and legacy
// VTK polylines with the speed as point scalar (colour by speed in ParaView).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace entrain::dem::experiment {

struct TrajectoryPoint {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double speed_m_s = 0.0;
};

struct Trajectory {
  std::uint64_t grain_id = 0;
  std::vector<TrajectoryPoint> points;
};

/// CSV: grain_id,t_s,x_m,y_m,z_m,speed_m_s. Throws RuntimeError if the file cannot be written.
void write_trajectories_csv(const std::string& path, const std::vector<Trajectory>& tr);
/// Legacy VTK POLYDATA, one polyline per grain, POINT_DATA "speed_m_s" and CELL_DATA "grain_id".
void write_trajectories_vtk(const std::string& path, const std::vector<Trajectory>& tr);

}  // namespace entrain::dem::experiment
