// Geometric bed statistics computed the same way for entrain's beds and peer codes' dumps:
// solid fraction (exact sphere-slab volumes), coordination (overlapping pairs), surface height.
#pragma once

#include <cstddef>
#include <vector>

namespace entrain::dem::bed {

/// Grain centres and radii of a bed in a box periodic in x and y.
struct Packing {
  std::vector<double> x, y, z, r;
  double lx_m = 0.0, ly_m = 0.0;  ///< periodic lengths; the floor is at z = 0
  std::size_t size() const { return x.size(); }
};

/// Volume of a sphere (centre height zc, radius r) between z = a and z = b (a < b).
double sphere_slab_volume(double zc, double r, double a, double b);

/// Solid fraction of the slab [z_lo, z_hi] over the periodic footprint lx * ly.
double solid_fraction(const Packing& p, double z_lo_m, double z_hi_m);

/// Horizontal-mean solid-fraction profile in bins of width dz from 0 to z_max.
std::vector<double> solid_fraction_profile(const Packing& p, double dz_m, double z_max_m);

/// Number of partners of each grain: pairs with centre distance < r_i + r_j + gap_m
/// (periodic x, y). Cell list, O(N).
std::vector<int> contact_counts(const Packing& p, double gap_m = 0.0);

/// Mean contact count over the grains whose centres lie in [z_lo, z_hi] (all partners count,
/// wherever they lie). Floor contacts are not counted: the coordination is grain-grain.
double mean_coordination(const Packing& p, double z_lo_m, double z_hi_m, double gap_m = 0.0);

/// Surface height: the highest z at which the profile (bins d/20) still holds at least half the
/// bulk solid fraction, the bulk being the mean over [2 d, z_top_max / 2].
double surface_height(const Packing& p, double diameter_m);

/// Highest grain top (z + r); 0 for an empty packing.
double max_top(const Packing& p);

}  // namespace entrain::dem::bed
