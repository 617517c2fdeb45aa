// Structure-of-arrays particle store. Grains are addressed by a stable 64-bit id; their index
// in the arrays changes when the engine re-sorts grains by cell (at neighbour rebuilds) or
// removes grains. Use Engine::index_of(id) after any step to find a grain again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace entrain::dem {

struct ParticleStore {
  std::vector<std::uint64_t> id;      ///< stable, unique, never reused within one engine
  std::vector<double> radius;         ///< m
  std::vector<double> mass;           ///< kg, rho pi d^3 / 6
  std::vector<double> inv_mass;       ///< 1/kg
  std::vector<double> inertia;        ///< kg m^2, I = m d^2 / 10 (solid sphere, Eq. 2)
  std::vector<double> inv_inertia;    ///< 1/(kg m^2)
  std::vector<double> x, y, z;        ///< position, m (periodic axes wrapped at rebuilds only)
  std::vector<double> vx, vy, vz;     ///< velocity, m/s
  std::vector<double> wx, wy, wz;     ///< angular velocity, rad/s
  std::vector<double> fx, fy, fz;     ///< force of the last evaluation, N (contacts, gravity, hooks)
  std::vector<double> tx, ty, tz;     ///< torque of the last evaluation, N m
  std::vector<std::uint8_t> frozen;   ///< 1: not integrated, zero velocity, still a contact partner

  std::size_t size() const { return id.size(); }
};

}  // namespace entrain::dem
