#pragma once
/// @file cement_sample.hpp
/// `cement`: a test sample cut from a packing, its cement phase by one of the paper's three
/// schemes, and the loading platens (paper §4.3, DESIGN §1, §6; docs/cement.md).
#include <cstdint>
#include <functional>
#include <string>

#include "geom/cement_geometry.hpp"
#include "pd/model.hpp"
#include "pd/wrap_sample.hpp"

namespace pd {

/// Options of `cement` (command line: DESIGN §6). Lengths in m.
struct CementSampleOptions {
  /// none | bonds | clogs | clogs-defects. none: the input as it is, only platens added.
  std::string scheme = "bonds";
  double diameter = 0.05;        ///< sample diameter D [m]
  double height = 0.10;          ///< sample height H [m] (uniaxial)
  /// uniaxial: a vertical D × H cylinder; brazilian: a D × t disc on its edge, its axis along
  /// x, loaded across its vertical diameter (ASTM D3967, ISRM 1978; docs/cement.md). With
  /// scheme none the input is measured as such a disc (wrap_sample).
  std::string test = "uniaxial";
  /// Brazilian disc thickness t along x [m]; in (0, D]: ASTM D3967 asks t/D of 0.2–0.75, ISRM
  /// about 0.5 (the default with D = 0.05).
  double thickness = 0.025;
  bool truncate = true;          ///< false: keep the whole packing (D, H from the mould and the rocks)
  double spacing = 0.003;        ///< point spacing of re-discretised rocks and of the cement [m]
  std::string cement_method = "tet";  ///< tet (as mesh2points) | lattice
  /// Points of the rocks the cylinder cuts: tet | lattice. Use the method that made the
  /// packing's points, so that cut and whole rocks have the same point size (a tet cut rock
  /// in a lattice sample has points ~10× smaller in volume, which multiply the bonds and cut
  /// the time step).
  std::string rock_method = "tet";
  int cylinder_segments = 128;   ///< sides of the sample cylinder's mesh
  /// Rock pieces of a truncation below this volume are dropped (slivers of rocks that touch
  /// the cylinder) [m³].
  double min_piece_volume = 1e-9;
  /// > 0: cement points closer than this × spacing to a rock point are removed, their volume
  /// shared by the rest of their body; then, of any two points of different bodies closer
  /// than that (touching rocks, touching cement bodies), the later body's (thin_close_points.hpp).
  /// (Tet points of mesh2points lie as close as 0.05 ×
  /// spacing to a body's surface, so rock and cement points meet that close across an
  /// interface); a body left without points is dropped (cement_volume_dropped) and the
  /// achieved fraction counts only the bodies kept. 0: none removed.
  double min_point_distance = 0;
  /// Cement bodies whose volume is below this × spacing³ are dropped before they get points
  /// (cement_volume_dropped; the achieved fraction counts only the bodies kept). Such a body
  /// is below the resolution: it mostly gets points only at spacing/8 or finer, a few whose
  /// bonded family is a fraction of a millimetre across, so their LPS stiffness is far above
  /// the stable-step estimate of DESIGN §3.5 (a 16-point body of spacing³/256 at a sample's
  /// cut surface diverged from the first steps at safety factor 0.35 and was stable at 0.1:
  /// docs/validation.md §7). 1/64 is one point of the spacing/4 lattice: in the campaign's 51
  /// samples it drops 0–4 bodies and ≤ 0.01 % of the cement. 0: none dropped.
  double min_cement_body = 1.0 / 64.0;
  /// Drop every cut rock piece and cement body that the point method cannot point at
  /// `spacing` (it would get points on a lattice halved until they come), after the cement is
  /// made: the cement's geometry is the default's, and only their points go. Below the
  /// resolution their fine points set the measured bond step bound: without them it rises from
  /// 1.10–5.73e-7 to 5.71–5.73e-7 s on the quickstart's nine samples, and `pdsolve
  /// --bond-step-bound measured --safety-factor 0.5` takes 0.67× the default's steps there. UCS moves
  /// by +0.1 ± 0.7 % (bonds), −2.2 ± 0.7 % (clogs) and +4.1 ± 8.9 % (clogs-defects; one seed
  /// +14 %), for a cement fraction lower by 0.0005–0.0014 (absolute; docs/solver.md §5), and
  /// on the smoke's samples the pair takes 1.30–1.44× the steps. Their space is left void;
  /// the cement's volume dropped is counted (cement_volume_dropped). Off by default: every
  /// committed sample keeps them.
  bool drop_unresolved = false;
  geom::CementOptions cement;    ///< scheme parameters; scheme and seed are set from here
  Material cement_material = default_material("cement");
  /// s_c of the rock–cement bonds = this × the cement's s_c (/sample@interface_critical_stretch,
  /// DESIGN §3.3). 0.5 because the interfacial transition zone of concrete is weaker than its
  /// paste (Hsu & Slate 1963, ACI J. 60(4):465–486, measured paste–aggregate bond strengths well
  /// below the paste's tensile strength); 0.5 is a round value within that range, not a
  /// measurement of ours: docs/validation.md measures its effect. In (0, 10].
  double interface_factor = 0.5;
  /// ≥ 0: the s_c of the materials of the rock bodies (a calibrated granite, DESIGN §4);
  /// < 0: the input's.
  double rock_critical_stretch = -1;
  /// > 0: the horizon of the rock bodies' materials [m]; ≤ 0: the input's. With
  /// rediscretise_rocks, a sample at another spacing than its packing's points needs the
  /// horizon of that spacing (the solver takes one horizon for all materials).
  double rock_horizon = 0;
  /// true: every rock, whole ones too, gets new points at `spacing` by `rock_method` on the
  /// sample's grid, as cut rocks do; false: rocks wholly inside keep the packing's points.
  /// true makes one packing (made at any spacing) the sample of any resolution: the
  /// convergence study of docs/validation.md §5 holds the packing fixed while h changes.
  bool rediscretise_rocks = false;
  WrapOptions wrap;              ///< platens
  std::uint64_t seed = 1;        ///< sample position, bonds' jitter, clogs, band
  /// Called with a short line at each stage ("truncating 70 rocks", …), may be empty.
  std::function<void(const std::string&)> log;
};

/// What happened, for the tool's log and the tests.
struct CementSummary {
  int rocks_in = 0;              ///< rock bodies of the packing
  int rocks_inside = 0;          ///< wholly inside the sample (points kept)
  int rocks_cut = 0;             ///< cut by the cylinder (re-discretised)
  int rocks_dropped = 0;         ///< outside, or only slivers inside
  int rock_pieces = 0;           ///< bodies made from cut rocks
  int rock_pieces_unresolved = 0;  ///< cut pieces dropped by drop_unresolved
  /// Height of the bed's top over the floor, over the sample's disc [m]: where its rock
  /// fraction by height, smoothed over d̄, falls below half its plateau (bed_profile.hpp).
  double packing_height = 0;
  /// The bed over the sample's disc: its lower and upper edges (half the plateau) [m].
  double bed_base = 0, bed_surface = 0;
  double mean_size = 0;          ///< d̄: mean volume-equivalent diameter of the rocks [m]
  double mould_diameter = 0;     ///< the packing's mould, or the rocks' extent [m]
  /// The dense interior over the sample's disc (dense_interior): floor + d̄ … top − d̄ [m],
  /// and its median rock fraction by height.
  double dense_bottom = 0, dense_top = 0, bed_plateau = 0;
  /// Whether the sample lies inside that interior; false: the bed is shorter than H + 2 d̄ and
  /// the sample includes loose floor or top layers (pack more particles).
  bool window_in_dense = true;
  double sample_z0 = 0;          ///< bottom of the sample [m]
  int cement_bodies = 0;
  /// Cement bodies too small or thin for `spacing` (no tetrahedron), discretised at a finer
  /// one (halved until points come, at most 5 times).
  int cement_bodies_refined = 0;
  /// Cement bodies dropped for a volume below min_cement_body × spacing³ (their volume is in
  /// cement_volume_dropped).
  int cement_bodies_too_small = 0;
  int cement_bodies_unresolved = 0;  ///< cement bodies dropped by drop_unresolved
  std::size_t cement_points = 0, rock_points = 0;
  /// Cement points removed by min_point_distance, and the volume of bodies left without any.
  std::size_t cement_points_thinned = 0;
  /// Points then removed for lying closer than min_point_distance × spacing to a point of
  /// another body: of touching rocks, touching cement bodies (thin_close_points.hpp).
  std::size_t points_thinned = 0;
  /// Lattice points of finer-spaced bodies above the top layer of the sample's grid,
  /// z0 + ⌊H/h⌋·h, removed so that the platen seats on the sample (cement_sample, step 1).
  std::size_t points_above_top = 0;
  /// Points of rocks kept whole (their own lattice, from the packing) that reach above that
  /// layer or below the sample's bottom z0, removed for the same reason (a whole rock 0.09 mm
  /// above the others held the top platen of a 210k-point sample: 60 points carried it).
  std::size_t whole_rock_points_clipped = 0;
  double cement_volume_dropped = 0;  ///< [m³]
  /// Cement points found inside a rock (SurfaceQuery::inside); must be 0.
  std::size_t cement_points_in_rock = 0;
  double rock_fraction = 0, cement_fraction = 0, void_fraction = 0;
  geom::CementGeometry geometry; ///< bonds, clogs, band, fractions, Boolean timings
  double seconds_truncate = 0, seconds_cement = 0, seconds_points = 0;
};

/// Builds a sample from a packing:
///
/// 1. truncation (unless !truncate): a D × H cylinder on the mould's axis at a seeded random
///    height inside the bed's dense interior over the sample's disc (one mean rock size d̄
///    above the bed's lower edge, one below its top, from the rock fraction by height:
///    bed_profile.hpp), or centred on that interior when the bed is too short
///    (window_in_dense false). The mould is pack's: /packing/mould_diameter about the z axis (x = y = 0),
///    floor at /packing/mould_floor_z; without them, the vertical axis through the points'
///    volume centroid and the rocks' largest radial extent. Rocks wholly inside keep their points; rocks cut by the cylinder keep their
///    inside part (exact intersection; cut faces on the cylinder) and are re-discretised as
///    mesh2points does (surface_points); rocks outside are dropped.
///    A body too small or thin for `spacing` (Mesh_3 makes no tetrahedron) is discretised at
///    half the spacing, and so on, at most five times. Lattice samples end at the grid's top
///    layer, z0 + ⌊H/h⌋·h: finer-spaced points above it are removed (a piece left without
///    points is dropped), since a few of them would seat the top platen off the sample.
/// 2. cement (geom::cement_geometry) for the scheme; each cement solid becomes a body of
///    kind cement, discretised at `spacing` (tet as mesh2points, or lattice). With
///    cement.fill_voids (scheme bonds, cement_method lattice) one body fills every void: its
///    points are the sample grid's points in the cylinder and in no rock (geom::fill_points),
///    its fraction is 1 − the rock fraction, and /sample@void_fraction is 0.
///    With min_point_distance > 0, cement points too close to rock points are removed.
/// With test brazilian the cylinder is a D × t disc with its axis along x (disc_cylinder: its
/// centre where a vertical window of height D around it would be cut), made in a frame turned
/// so that its axis is z (the steps above unchanged) and turned back before the platens.
/// 3. platens (wrap_sample); /sample records the scheme, target and achieved cement fraction,
///    rock and void fractions, D, H, centre, axis z, seed, and the bondable rock–cement body
///    pairs: those whose surfaces meet (from the Booleans, not from point proximity).
///
/// @param[in]  in      model of stage packing (or particles), rock bodies with surfaces
/// @param[in]  opt     options
/// @param[out] summary optional
/// @return model of stage sample
/// @throws geom::InputError for a sample larger than the packing ("sample height 0.1 m
///         exceeds the packing's 0.08 m: …"), a cement fraction above the void fraction or
///         beyond the scheme's reach, bodies without surfaces, bad options (fill_voids with a
///         scheme other than bonds or with tet cement points, a test other than uniaxial or
///         brazilian, a disc thickness that is not in (0, D] or not finite, brazilian with
///         truncate false)
Model cement_sample(const Model& in, const CementSampleOptions& opt, CementSummary* summary = nullptr);

}  // namespace pd
