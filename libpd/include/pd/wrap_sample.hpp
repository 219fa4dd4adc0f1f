#pragma once
/// @file wrap_sample.hpp
#include <array>
#include <cmath>
#include <string>

#include "pd/model.hpp"

namespace pd {

/// How `cement --scheme none` turns bodies into a loadable sample.
struct WrapOptions {
  /// "body": two PD discs of the platen material in contact with the sample (paper §5.1,
  /// DESIGN §3.5); "rigid": two planes, no points.
  std::string platen_mode = "body";
  double platen_thickness = 0.01;  ///< disc thickness [m] (body mode), > 0
  double platen_diameter = 0;      ///< [m]; 0 = 1.2 × the sample diameter
  double spacing = 0;              ///< platen lattice spacing [m]; 0 = median V^(1/3) of the sample
  Material platen = default_material("platen");  ///< its horizon is set to the sample's
  /// Body mode: x, y [m] of a cube corner of the platens' lattice; NaN: the sample's axis.
  /// `cement` passes the grid of its lattice points, so that each end point of the sample
  /// faces a platen point exactly one spacing away and the platens seat on all at once (on
  /// grids offset sideways a platen first met a few points: the stress stayed near zero
  /// for the first 0.09 % of strain of a 100 mm sample).
  std::array<double, 2> grid_origin{NAN, NAN};
  /// uniaxial: a model without /sample is measured as a cylinder along z; brazilian: as a disc
  /// on its edge, axis along x, loaded across its vertical diameter (/sample@test, thickness).
  /// A model with /sample keeps its own test.
  std::string test = "uniaxial";
};

/// Wraps every body of a particles or packing model into a sample loaded along z: measures
/// its diameter D (twice the largest radial extent of the body surfaces about the vertical
/// axis through their centroid) and height H₀ (extent in z), and adds the platens touching
/// its lowest and highest material points (faces at min/max of z ∓ radius, so nothing
/// overlaps at the start). Rock–cement body pairs whose points touch are
/// recorded as bondable. An existing /sample (from `cement`) keeps its D, H₀ and fractions.
/// With opt.test brazilian a model without /sample is a disc: D twice the largest distance
/// from the x axis through the centroid, t its extent in x, H₀ its extent in z; the platens
/// then touch it at the bottom and top of its vertical diameter.
/// @param[in] in   model of stage particles, packing or sample, ≥ 1 point
/// @param[in] opt  options
/// @return model of stage sample
/// @throws geom::InputError for an empty model or impossible options, a "disc" thicker than its
///         diameter
Model wrap_sample(const Model& in, const WrapOptions& opt);

}  // namespace pd
