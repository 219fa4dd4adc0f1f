#pragma once
/// @file surface_normals.hpp
/// Current outward normals of surface points of deforming PD bodies (DESIGN.md §3.4), for the
/// touch-aware contact.
#include <cstdint>
#include <span>

#include "pd/contact.hpp"

namespace pd {

/// How the current normal of a surface point is found.
enum class NormalMethod {
  /// DESIGN §3.4: the unit vector from the volume-weighted centroid of the point's family
  /// (intact bonds, same body, deformed positions) to the point. Needs no reference normal;
  /// tilted within δ of edges and corners, where the family is cut by two faces.
  centroid,
  /// Nanson's formula n ∝ F⁻ᵀ n⁰ for a material surface: the reference normal n⁰ (from the
  /// body's surface mesh, /points/normal) carried by the least-squares deformation gradient F
  /// of the family, F = (Σ V_k η_k ⊗ ξ_k)(Σ V_k ξ_k ⊗ ξ_k)⁻¹ (η = y_k − y_i, ξ = x_k − x_i).
  /// Exact for every affine motion, rotations included, and as good as the mesh normal at
  /// edges. Falls back to `centroid` where n⁰ = 0 (a crack face) or F is degenerate.
  deformed_reference,
};

/// Current outward unit normals of the listed points.
/// @param[in]  x        #N×3 reference positions [m]
/// @param[in]  y        #N×3 current positions [m]
/// @param[in]  volume   #N point volumes [m³]
/// @param[in]  reference_normal  #N×3 reference outward normals (zero rows: unknown), or empty
/// @param[in]  method   centroid or deformed_reference
/// @param[in]  request  #P points and, for each, the neighbours (same body, bonded) to use: the
///                      contact passes the family within 2 r_c + 2 skin (the centroid of that
///                      part of the family; F is exact for affine motion from any ≥ 3
///                      non-coplanar neighbours)
/// @param[out] normals  #P×3 unit normals; a zero row where none is defined (no neighbours,
///                      or a centroid on the point itself)
/// @param[out] from_gradient  #P flags, or empty (not written): 1 where the normal is
///                      Nanson's (deformed_reference with a family that fixes F), 0 where it
///                      fell back to the centroid or is undefined
void current_normals(std::span<const double> x, std::span<const double> y, std::span<const double> volume,
                     std::span<const double> reference_normal, NormalMethod method, const NormalRequest& request,
                     std::span<double> normals,
                     std::span<std::uint8_t> from_gradient = {});

}  // namespace pd
