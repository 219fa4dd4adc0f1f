#pragma once
/// @file sample_cylinder.hpp
/// The test specimen's cylinder (DESIGN §1, cement): vertical axis, nominal D × H.
#include "geom/mesh.hpp"

namespace geom {

/// A vertical cylinder, meshed as a regular prism of `segments` sides whose cross-section
/// has the circle's area exactly (circumradius R·sqrt(2π / (n sin(2π/n))), 1.0001 R for
/// n = 128), so that the mesh encloses π R² H and fractions of the mesh volume are fractions
/// of the nominal cylinder; its sides stay within ±0.02 % of R of the circle.
struct SampleCylinder {
  double cx = 0, cy = 0;   ///< axis position [m]
  double z0 = 0;           ///< bottom face height [m]
  double radius = 0.025;   ///< nominal radius R = D/2 [m]
  double height = 0.1;     ///< H [m]
  int segments = 128;      ///< polygon sides n of the mesh (≥ 8)
  /// Angle of the polygon's first vertex about the axis [rad]; a random one keeps the
  /// cylinder's faces in general position relative to the bodies it cuts.
  double phase = 0;

  /// Circumradius of the equal-area polygon [m].
  double polygon_radius() const;
  /// π R² H [m³], which the mesh encloses.
  double volume() const;
  /// Closed outward surface: the prism (cylinder_mesh turned by `phase`).
  Mesh mesh() const;
  /// Whether p lies inside the prism (the mesh's solid), boundary excluded.
  /// @param[in] p 3 coordinates [m]
  bool contains(const double p[3]) const;
};

}  // namespace geom
