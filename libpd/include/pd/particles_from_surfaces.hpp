#pragma once
/// @file particles_from_surfaces.hpp
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geom/point_sample.hpp"
#include "pd/model.hpp"

namespace pd {

/// How `mesh2points` discretises surfaces (DESIGN.md §1, §6).
struct ParticleOptions {
  std::string method = "tet";  ///< tet: Mesh_3, one point per tetrahedron; lattice: cubic grid
  double spacing = 0.003;      ///< target point spacing [m] (tet: cell size; lattice: h)
  double unit = 1.0;           ///< factor from file units to metres (1e-3 for mm)
  int repeat = 1;              ///< copies of each surface (for packing), ≥ 1
  double scale_min = 1.0;      ///< each copy is scaled by a factor drawn uniformly in
  double scale_max = 1.0;      ///< [scale_min, scale_max] about its centroid
  std::uint64_t seed = 1;      ///< seeds the scale factors
  /// Tet mode: chordal-error bound of the re-meshed boundary / Mesh_3 cell size (= 2 ×
  /// spacing), i.e. 0.2 × spacing. Smaller values refine the boundary: more, smaller points
  /// (0.05 halves the median spacing); the point volumes are corrected either way.
  double facet_distance_ratio = 0.05;
  /// Tet mode: protect sharp edges whose dihedral angle deviates from flat by more than this
  /// [deg]; 0 = none (scanned particles are smooth, and protecting their facet edges gives
  /// slivers). Use e.g. 60 for boxes and cylinders.
  double feature_angle = 0.0;
  /// Lattice mode: the grid's origin [m] (points at origin + h·(i+½, j+½, k+½)). `cement`
  /// puts it on the sample's bottom centre, so that every cut body's end layer lies h/2 from
  /// the cut plane and the platens seat on all of them at once.
  std::array<double, 3> lattice_origin{0.0, 0.0, 0.0};
  Material material = default_material("rock");  ///< material of every body
  BodyKind kind = BodyKind::rock;                ///< kind of every body
  /// Called after each surface is discretised (done, total), from one thread at a time.
  std::function<void(std::size_t, std::size_t)> progress;
};

/// What happened to one input surface.
struct SurfaceSummary {
  std::string file;
  std::size_t points = 0;          ///< points of one copy
  double volume = 0;               ///< enclosed volume of the validated surface [m³]
  double volume_correction = 1;    ///< factor applied to the tet point volumes
  double uncorrected_error = 0;    ///< (Σ raw point volume − volume)/volume
  double median_spacing = 0;       ///< median V^(1/3) of the points [m]
  bool flipped = false;            ///< orientation was reversed to point outward
};

/// Discretises one validated surface exactly as particles_from_surfaces does (tet: Mesh_3
/// with cell size 2 × spacing and the options' facet and feature bounds; lattice: cubic
/// grid of that spacing), so that other tools (cement) make points by the same rules.
/// @param[in] mesh validated, outward closed surface [m]
/// @param[in] opt  method, spacing, facet_distance_ratio, feature_angle
/// @return the points (tet volumes corrected to the enclosed volume)
/// @throws geom::InputError as tet_points / lattice_points
geom::PointSample surface_points(const geom::Mesh& mesh, const ParticleOptions& opt);

/// Reads, validates and discretises each surface into one body of material points
/// (`repeat` copies each, randomly scaled), as the particles stage of the schema.
/// @param[in]  files   #S surface files (STL, OBJ, PLY, OFF)
/// @param[in]  opt     options
/// @param[out] summary optional, one entry per file
/// @return model of stage particles with S × repeat bodies
/// @throws geom::InputError naming the file for unreadable, open, non-manifold or
///         self-intersecting surfaces, and for impossible options
Model particles_from_surfaces(const std::vector<std::string>& files, const ParticleOptions& opt,
                              std::vector<SurfaceSummary>* summary = nullptr);

}  // namespace pd
