#pragma once
/// @file pack_placement.hpp
/// The initial configuration of a packing (docs/pack.md §1): N particles cycling through the
/// shapes of a particles file, randomly rotated and scaled, dropped one by one straight down a
/// tall cylindrical mould onto the floor or the particles already there, without overlap.
#include <cstdint>
#include <vector>

#include "pd/model.hpp"
#include "pd/mould.hpp"

namespace pd {

struct PlacementOptions {
  int count = 70;              ///< N particles
  Mould mould;                 ///< where they go
  std::uint64_t seed = 1;      ///< seeds rotations, scales and positions (std::mt19937_64)
  double scale_min = 1.0;      ///< scale factors drawn uniformly in [scale_min, scale_max]
  double scale_max = 1.0;
  /// Smallest clearance between the point balls of two particles, and of a particle and the
  /// mould [m]; 0: the median spacing V^(1/3) of the surface points (so that no surface can
  /// reach into another between its points).
  double gap = 0;
  /// Mean rock fraction of the initial column: its height starts at Σ V/(fraction · π D²/4).
  double fraction = 0.25;
  /// Random positions tried per particle below the top before the top is raised.
  int tries = 1000;
  int rotation_tries = 100;    ///< rotations drawn per particle before it is declared too wide
};

/// Where each particle goes: x' = c_k + R(q_k) s_k (x − c_src) for the points x of its source
/// body, whose volume centroid is c_src.
struct Placement {
  std::vector<int> source;             ///< #N source body of each particle
  std::vector<double> scale;           ///< #N s_k
  std::vector<double> rotation;        ///< #N×4 q_k (w, x, y, z)
  std::vector<double> centroid;        ///< #N×3 c_k [m]
  std::vector<double> source_centroid; ///< #S×3 volume centroid of each source body [m]
  double gap = 0;                      ///< the clearance used [m]
  std::size_t size() const { return source.size(); }
};

/// Random sequential addition in a column above the floor whose top starts at
/// Σ V/(fraction · π D²/4): particle k takes body k mod S and a scale s_k; each try draws a
/// uniformly random rotation (redrawn while it does not fit the mould's width), a uniformly
/// random centroid over the disc where it fits and a uniformly random height where it stays
/// between the floor and the top; the first try whose point balls (radius r) keep the
/// clearance from every ball placed before is kept. After `tries` failures the top rises by a
/// quarter of the particle's size (randomly oriented elongated particles in a mould 3 sizes
/// wide jam at a mean fraction of about 0.2).
/// @param[in] particles  stage particles: each body one particle (points, surface flags)
/// @param[in] opt        options
/// @throws geom::InputError for zero particles, a count < 1, a body without (surface)
///         points, a platen body, a bad scale range, or a particle that does not fit in the
///         mould in any of `rotation_tries` orientations
Placement initial_placement(const Model& particles, const PlacementOptions& opt);

/// The placed particles as a model: points (positions, volumes s³V, radii sr, rotated
/// normals), bodies (names "<source>#<k>", surfaces moved alike) and the materials.
/// @param[in] particles  the particles the placement was drawn from
/// @param[in] placement  the placement
Model placed_model(const Model& particles, const Placement& placement);

}  // namespace pd
