// Output of the engine state for people and scripts: legacy VTK grains for ParaView
// (positions, radius, velocity, angular velocity, id, frozen; contacts or bonds as lines with
// the normal force), and a one-line-per-sample CSV / final JSON summary.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "dem/core/engine.hpp"

namespace entrain::dem {

enum class VtkLines { contacts, bonds, none };

/// Writes a legacy ASCII .vtk POLYDATA file. Throws RuntimeError on I/O failure. Lines across a
/// periodic boundary are drawn to the minimum image of the partner (they stick out of the box).
void write_vtk(const Engine& e, const std::string& path, VtkLines lines);

/// One sample of the run for the summary files.
struct Summary {
  std::int64_t step = 0;
  double time_s = 0.0;
  std::size_t grains = 0;
  double kinetic_energy_J = 0.0;
  double rotational_energy_J = 0.0;
  double elastic_energy_J = 0.0;
  double potential_energy_J = 0.0;
  double max_speed_m_s = 0.0;
  std::size_t contacts = 0;
  std::size_t bonds = 0;
  std::size_t broken_bonds = 0;
  std::int64_t neighbour_rebuilds = 0;
  std::size_t pairs_listed = 0;  ///< half neighbour list size after the last rebuild
};

Summary summarize(const Engine& e);
nlohmann::json to_json(const Summary& s);
/// {"id_a", "id_b", "position_m", "time_s", "step", "mode", "force_N"}; mode is "tension",
/// "shear" or "separation".
nlohmann::json to_json(const BrokenBond& b);

/// CSV with a header line; one row per add().
class SummaryCsv {
 public:
  explicit SummaryCsv(const std::string& path);
  void add(const Summary& s);

 private:
  std::ofstream f_;
  std::string path_;
};

}  // namespace entrain::dem
