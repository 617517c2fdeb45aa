// Walls: the faces of the box with Boundary::wall, each a contact partner of the grains (the
// contact law's partner of infinite mass at rest, dem/contact/), with a tangential history per
// grain and the list of grains near it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/contact/coefficients.hpp"
#include "dem/core/config.hpp"
#include "dem/core/grains.hpp"

namespace entrain::dem {

/// Wall history of one grain at one face.
struct WallHist {
  double hx = 0.0, hy = 0.0, hz = 0.0, fn = 0.0;
};

/// Face w of the box: axis w / 2, lower (even w) or upper (odd w) plane.
inline double face_plane(const Box& b, int w) {
  const bool upper = w & 1;
  switch (w / 2) {
    case 0: return upper ? b.hi.x : b.lo.x;
    case 1: return upper ? b.hi.y : b.lo.y;
    default: return upper ? b.hi.z : b.lo.z;
  }
}

/// The six faces' boundary kinds, in face order (x_lo x_hi y_lo y_hi z_lo z_hi).
inline void face_boundaries(const Box& b, Boundary (&f)[6]) {
  const Boundary v[6] = {b.x_lo, b.x_hi, b.y_lo, b.y_hi, b.z_lo, b.z_hi};
  for (int w = 0; w < 6; ++w) f[w] = v[w];
}

struct Walls {
  bool active[6] = {false, false, false, false, false, false};
  std::vector<WallHist> hist[6];  ///< per face, sized N when that face is a wall
  /// Per wall face, the grains that can touch it before the next rebuild (find_near).
  std::vector<std::int32_t> near[6];
  bool near_valid = false;

  /// Which faces are walls; their history sized for n grains.
  void setup(const Box& b, std::size_t n);
  bool any() const;
  // The per-grain history follows the grain columns (grains.hpp).
  void push_grain();
  void compact(const std::vector<std::int64_t>& to);
  void permute(const std::vector<std::int32_t>& perm);
  /// Grains whose surface lay within one skin of face w at the last rebuild (the reference
  /// positions). A grain moves less than skin / 2 from there before the next rebuild, so no
  /// other grain can touch the wall, and the wall pass visits these only: the bottom layer of a
  /// bed instead of every grain. clear_others: zero the others' wall history, which is what the
  /// pass over every grain would do for a grain apart from the wall (at a rebuild; a restored
  /// state has it zero already).
  void find_near(const Box& b, const Grains& g, double skin, bool clear_others);
};

/// Everything the wall pass needs besides the grains and the walls.
struct WallPassSettings {
  contact::LawConstants law;
  double youngs_modulus_Pa = 0.0;
  double dt_s = 0.0;
  bool rotation = false, friction = false;
  bool every_grain = false;  ///< visit every grain, not only the near lists (the reference)
  /// Frozen grains feel the wall too (with resting pairs skipped: a frozen grain's force is
  /// then its true imbalance, which decides whether it sleeps on); off, they are skipped.
  bool frozen_too = false;
  int threads = 1;
};

/// Adds every active face's contact forces and torques to the grains' accumulators and
/// updates the wall history.
void wall_forces(Walls& walls, Grains& g, const Box& b, const WallPassSettings& s);

/// Calls f(face, grain, overlap) for every grain touching (overlap >= 0) an active wall face.
template <class F>
void for_each_wall_overlap(const Walls& walls, const Grains& g, const Box& b, F&& f) {
  for (int w = 0; w < 6; ++w) {
    if (!walls.active[w]) continue;
    const int axis = w / 2;
    const bool upper = w & 1;
    const double plane = face_plane(b, w);
    const double* pos = axis == 0 ? g.x.data() : axis == 1 ? g.y.data() : g.z.data();
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double gap = upper ? plane - pos[i] : pos[i] - plane;
      const double ov = g.radius[i] - gap;
      if (ov >= 0.0) f(w, i, ov);
    }
  }
}

}  // namespace entrain::dem
