#pragma once
/// @file damage_raster.hpp
/// Pictures of a sample's damage field φ (DESIGN §3.2: the broken share of a point's bonds),
/// rasterised by pdcgm itself so that the report shows the damage at failure without
/// ParaView (paper Fig. 20; plot_damage_sheet draws them). Each material point is splatted as
/// a square of side h (its spacing) on a grid in the sample's frame, seen across the axis:
/// * projection — every point, each pixel the largest φ of the points over it: where the
///   sample is damaged anywhere through its depth;
/// * section — only the points within a slab around the plane through the axis: the damage
///   inside the sample, as a cut shows it.
#include <vector>

#include "pd/model.hpp"

namespace pd {

/// Which picture render_damage draws.
enum class DamageView { projection, section };

/// How render_damage draws.
struct DamageRasterOptions {
  DamageView view = DamageView::projection;
  double spacing = 0;  ///< h, the sample's point spacing [m] (> 0): each point a square of side h
  double pixel = 0;    ///< pixel size [m]; 0: h/6 (a point 6 pixels wide)
  /// Section: half-thickness of the slab of points drawn around the plane through the axis
  /// [m]; 0: h (two point layers of a lattice: one layer leaves gaps in a tetrahedral set).
  double slab = 0;
};

/// A picture of the damage in the sample's frame: lateral coordinate a = (x − c)·e₁ across
/// the axis, height z = (x − c)·axis + H/2 above the sample's bottom face, c its centre; e₁ ⊥
/// axis (x̂ for the z axis; ŷ for a Brazilian disc, seen along its axis x̂), the view along
/// e₂ = axis × e₁ (ŷ; −x̂ for the disc) and the section the plane (x − c)·e₂ = 0.
struct DamageRaster {
  int width = 0;       ///< pixels across (a); 0: no picture
  int height = 0;      ///< pixels along the axis (z)
  double pixel = 0;    ///< pixel size [m]
  double left = 0;     ///< a at the left edge of column 0 [m]
  double bottom = 0;   ///< z at the lower edge of row 0 [m]
  /// #height×#width, row-major from the bottom row: the largest φ of the points drawn over
  /// the pixel; NaN where no point is.
  std::vector<float> damage;

  /// φ of pixel (column, row), NaN where no point is.
  float at(int column, int row) const { return damage[std::size_t(row) * std::size_t(width) + std::size_t(column)]; }
};

/// Rasterises the damage of one frame. The picture spans the sample's cylinder, a ∈ [−D/2,
/// D/2] and z ∈ [0, H], plus a margin of max(h, D/10) on each side for the bulging and
/// broken points of a failed sample; points outside it are clipped.
/// @param[in] x       #N×3 positions to draw [m], e.g. reference + displacement of a frame
/// @param[in] damage  #N φ ∈ [0, 1]
/// @param[in] sample  its centre, axis, diameter and height set the frame
/// @param[in] opt     view, spacing h (required), pixel and slab
/// @return the picture; every pixel whose centre lies within h/2 of a drawn point's (a, z) in
///   both a and z holds a value
/// @throws geom::InputError for arrays of different N, h ≤ 0, a sample without diameter or
///   height, or a picture over 4000 pixels a side (choose a larger pixel)
DamageRaster render_damage(const std::vector<double>& x, const std::vector<double>& damage,
                           const SampleInfo& sample, const DamageRasterOptions& opt);

}  // namespace pd
