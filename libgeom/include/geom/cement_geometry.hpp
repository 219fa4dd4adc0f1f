#pragma once
/// @file cement_geometry.hpp
/// The cement phase of a test sample by the paper's three cementation schemes (paper §4.3,
/// DESIGN §1 `cement`, docs/cement.md): bonds; bonds and clogs; bonds, clogs and a
/// discontinuity. Geometry only: closed cement surfaces with their exact volumes; libpd's
/// cement_sample turns them into bodies and points.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geom/mesh.hpp"
#include "geom/sample_cylinder.hpp"

namespace geom {

/// How the cement is built. Lengths in m, fractions of the sample cylinder's volume π R² H.
struct CementOptions {
  std::string scheme = "bonds";        ///< bonds | clogs | clogs-defects (paper schemes 1, 2, 3)
  double cement_fraction = 0.15;       ///< target cement volume / sample volume
  /// Scheme bonds only: the cement fills every void of the sample cylinder (cylinder less the
  /// rocks, no bonds and no Boolean), the paper's two-phase sample of scheme 1 at 50 % (§5.1:
  /// "the voids are filled by the cement"). Its fraction is the sample's void fraction;
  /// cement_fraction then only names the paper's fraction the sample stands for, and must
  /// lie within 0.1 of it. The bond options do nothing.
  bool fill_voids = false;
  /// Rocks closer than this (closest distance of their surfaces) get a bond (paper: 2 mm).
  double bond_gap = 0.002;
  /// Schemes clogs and clogs-defects: the bonds' share of the sample before the clogs grow
  /// (paper: 2 %).
  double initial_bond_fraction = 0.02;
  /// A bond's radius grows at most to this × the equivalent-sphere diameter of the smaller
  /// of its two rocks (the paper does not bound it; without a bound a bond would outgrow
  /// its particles).
  double max_bond_radius_ratio = 0.5;
  /// Each bond end lies this fraction of the rock's chord along the bond axis inside the
  /// rock (deep enough for the end disc to stay buried while the radius grows).
  double bond_depth_ratio = 0.4;
  int bond_segments = 24;              ///< sides of each bond's polygonal cylinder
  /// Clog burgeons: one per this much void volume [m³] (≈ 70 in a paper sample), unless
  /// clog_count > 0.
  double clog_void_per_burgeon = 1.5e-6;
  int clog_count = 0;                  ///< number of burgeons; 0 = from clog_void_per_burgeon
  int clog_level = 3;                  ///< icosphere level of a burgeon mesh (3: 1,280 faces)
  double band_width = 0.006;           ///< clogs-defects: width of the clog-free band [m]
  /// clogs-defects: the band's normal makes at most this angle with the sample axis [deg].
  double band_max_tilt = 60.0;
  double defect_fraction = 0.5;        ///< clogs-defects: share of the bonds meeting the band left out
  /// Spacing of the lattice whose void points give the growth factors [m] (0.5 mm: 1.6 M
  /// candidates in a 50 × 100 mm sample, fraction error ≈ 1e-4).
  double lattice_spacing = 0.5e-3;
  /// Cement solids smaller than this are dropped (slivers of the Booleans; too small to
  /// discretise) [m³]; their volume is reported.
  double min_solid_volume = 1e-10;
  std::uint64_t seed = 1;
};

/// The cement and how it was made.
struct CementGeometry {
  std::vector<Mesh> solids;          ///< #C closed cement surfaces (outer shell + cavities) [m]
  std::vector<double> volume;        ///< #C enclosed volumes [m³]
  /// CSR #C+1 / #touches: the rock bodies (indices into CementInput::rocks) whose surface
  /// each solid shares, found by vertex proximity (1e-7 m) to the rock surfaces.
  std::vector<int> touch_offset, touch_rock;

  // Bonds (#K), all pairs closer than bond_gap, defects included.
  std::vector<int> bond_rocks;       ///< #K×2 rock bodies joined
  std::vector<double> bond_gap;      ///< #K closest distance of the two surfaces [m]
  std::vector<double> bond_area;     ///< #K contact area [m²] (see cement_geometry)
  std::vector<double> bond_radius;   ///< #K final radius of the bond cylinder [m]
  std::vector<double> bond_axis;     ///< #K×6 bond cylinder ends (a then b) [m]
  std::vector<std::uint8_t> bond_kept;  ///< #K 0 for a defect (left out), else 1
  double bond_scale = 0;             ///< radius / sqrt(area/π), before the per-bond cap

  // Clogs (#L burgeons).
  std::vector<double> clog_centre;   ///< #L×3 [m]
  double clog_scale = 0;             ///< growth factor: burgeon size = scale × its base size
  double clog_base_size = 1e-3;      ///< equivalent diameter of burgeons at scale 1 [m] (0.6–1 ×)

  // clogs-defects: the band {p : |(p − band_point)·band_normal| < band_width/2}.
  std::array<double, 3> band_point{0, 0, 0}, band_normal{0, 0, 1};
  double band_width = 0;

  double target_fraction = 0;        ///< asked
  double cement_fraction = 0;        ///< Σ volume / sample volume (exact surfaces)
  double estimated_fraction = 0;     ///< from the void lattice, before the Booleans
  /// Cross-check: lattice_volume of the solids (another lattice offset), as a fraction.
  double lattice_fraction = 0;
  double bond_fraction = 0;          ///< the bonds' share (void lattice estimate)
  double void_fraction = 0;          ///< void lattice estimate of 1 − rock fraction
  double dropped_volume = 0;         ///< volume of solids below min_solid_volume [m³]
  std::size_t lattice_points = 0;    ///< lattice points in the sample
  double seconds_bonds = 0, seconds_growth = 0, seconds_booleans = 0;  ///< wall time
};

/// The rocks of a sample.
struct CementInput {
  /// #R rock bodies of the sample (truncated pieces or whole rocks), closed, outward,
  /// disjoint or touching [m]. Bonds join them; the void is the sample minus them.
  std::vector<Mesh> rocks;
  /// #W surfaces subtracted from the cement; inside the cylinder their union must equal
  /// that of `rocks` (the whole rocks of truncated pieces: subtracting them and then cutting
  /// by the cylinder gives the same solid as subtracting the pieces, without coplanar faces
  /// on the cylinder). Empty = `rocks`.
  std::vector<Mesh> subtract;
  SampleCylinder cylinder;           ///< the sample; the cement is clipped to it
};

/// Builds the cement of one scheme (paper §4.3):
///
/// * bonds (scheme 1): every rock pair whose surfaces come closer than bond_gap gets a
///   cylinder along the line through their two closest points, its ends jittered inside the
///   two rocks; base radius sqrt(A/π) with A the pair's contact area, the mean of the areas
///   of the faces of each rock whose centroid lies within bond_gap of the other; all radii
///   are scaled by one factor (each capped, max_bond_radius_ratio) until the cement volume
///   Σ bond ∖ rocks reaches the target;
/// * clogs (scheme 2): bonds grown to initial_bond_fraction, then irregular burgeons
///   (rockgen shapes, random orientation) centred at random void points, all grown by one
///   factor about their centres until bonds ∪ clogs ∖ rocks reaches the target;
/// * clogs-defects (scheme 3): as clogs, with a band of random tilt through the middle of the
///   sample kept free of clogs (burgeons only outside it, clipped by it, so the clogs form
///   at least two clusters on its two sides) and bonds meeting the band left out as
///   defects: every bond that spans it from side to side, and defect_fraction of the others.
/// * bonds with fill_voids: one solid, the cylinder less the rocks — the prism with every
///   rock surface turned inward as a cavity (a piece's cut faces then lie on the prism's
///   faces) — of volume π R² H − Σ V_rock, meeting every rock; no bonds, no Boolean.
///   Overlapping rocks of a packing make this surface self-intersect inside their lens
///   (parity still gives the cement everywhere else): discretise it with fill_points, not
///   with Mesh_3 or lattice_points.
///
/// Growth factors are found once, on a lattice of void points (Embree inside test): each
/// point's gauge — the factor at which a primitive's exact mesh reaches it — is computed, and
/// the factor that covers the target count of points is read off the sorted gauges. Then
/// the exact Booleans run once: union of the primitives (union_all), rocks subtracted
/// (Subtractor: each solid of the union minus the rocks near it), clipped by the cylinder,
/// split into solids (split_solids). The cement
/// surface where it meets a rock lies on that rock's faces.
///
/// @param[in] in  rocks and sample cylinder
/// @param[in] opt options
/// @return the cement solids and the record of how they were made
/// @throws InputError for an unknown scheme, bad options, a target above the void fraction
///         or above what the scheme can reach in this sample (the message gives the maximum),
///         fill_voids with a scheme other than bonds or a target more than 0.1 from the fill's
CementGeometry cement_geometry(const CementInput& in, const CementOptions& opt);

}  // namespace geom
