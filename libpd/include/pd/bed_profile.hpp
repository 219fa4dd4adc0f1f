#pragma once
/// @file bed_profile.hpp
/// The rock fraction of a packing by radius and by height (docs/pack.md §5), and the part of
/// the bed dense enough to cut a sample from (docs/cement.md, "Cut window").
#include <cstddef>
#include <vector>

#include "geom/mesh.hpp"

namespace pd {

/// A vertical cylinder (axis through cx, cy) divided into annuli of width dr and slabs of
/// height dz, from `bottom` up.
struct ProfileGrid {
  double cx = 0, cy = 0;  ///< axis [m]
  double radius = 0;      ///< outer radius [m]
  double bottom = 0;      ///< [m]
  double top = 0;         ///< [m]
  double dr = 0;          ///< annulus width [m]; ≥ radius: one annulus
  double dz = 0;          ///< slab height [m]
};

/// Lattice counts of a ProfileGrid: samples and samples inside some rock, per (annulus, slab).
struct BedProfile {
  ProfileGrid grid;
  int nr = 0, nz = 0;                ///< annuli, slabs
  std::vector<std::size_t> samples;  ///< #nr × #nz (annulus-major: ir · nz + iz)
  std::vector<std::size_t> inside;   ///< #nr × #nz, of them in some rock
  /// Rock fraction of each slab over the annuli ir < nr_max (all: nr_max < 0); NaN where empty.
  std::vector<double> by_height(int nr_max = -1) const;
  /// Rock fraction of each annulus over the slabs iz0 ≤ iz < iz1; NaN where empty.
  std::vector<double> by_radius(int iz0, int iz1) const;
  /// Rock fraction over the annuli ir < nr_max (all: < 0) and slabs iz0 ≤ iz < iz1.
  double fraction(int nr_max, int iz0, int iz1) const;
};

/// Counts the cell centres h (i + ½) of a cubic lattice through the origin that lie in the
/// grid's cylinder, and those inside some surface (Embree ray parity, geom::SurfaceQuery;
/// overlapping rocks count once), per annulus and slab. Integer counts: the result does not
/// depend on the thread count. Error as pack_fraction.hpp's rock_fraction: ~0.2 % of a
/// region holding many particles at h = d̄/40, ~0.5 % at d̄/20.
/// @param[in] surfaces  #B closed outward rock surfaces [m]
/// @param[in] grid      where to measure, and the bins
/// @param[in] spacing   lattice spacing h [m], > 0
/// @throws geom::InputError for a non-positive spacing or bin, or more than 2³¹ samples
BedProfile bed_profile(const std::vector<geom::Mesh>& surfaces, const ProfileGrid& grid, double spacing);

/// The dense part of a bed of particles of mean size d̄, from its rock fraction by height over
/// the sample's disc (docs/cement.md, "Cut window"). The bed rests on a floor (gravity) or is
/// held off it (pack --body-force isotropic); either way its lower and upper edges are loose
/// over about one particle size (measured on the quickstart's packings: docs/cement.md).
struct DenseInterior {
  double plateau = 0;  ///< median of the d̄-smoothed profile between base + d̄ and surface − d̄
  double base = 0;     ///< the bed's bottom: lowest height where the smoothed profile is ≥ plateau / 2 (or z0) [m]
  double surface = 0;  ///< the bed's top: highest height where the smoothed profile is ≥ plateau / 2 [m]
  double bottom = 0;   ///< base + d̄: above the floor's (or the lower edge's) loose layer [m]
  double top = 0;      ///< surface − d̄: below the loose, rough top layer [m]
};

/// Locates the dense interior of a bed.
/// @param[in] profile    rock fraction per slab (NaN: no sample), slab k = [z0 + k dz, z0 + (k+1) dz)
/// @param[in] z0         bottom of slab 0: the floor, or the rocks' lowest point [m]
/// @param[in] dz         slab height [m]
/// @param[in] mean_size  d̄ [m]
/// @return top < bottom when the bed is too short to have an interior
DenseInterior dense_interior(const std::vector<double>& profile, double z0, double dz, double mean_size);

}  // namespace pd
