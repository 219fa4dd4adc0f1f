#pragma once
/// @file cement_steps.hpp (private)
/// The steps of cement_sample (docs/cement.md), in the order it calls them: the sample
/// cylinder in the packing (cement_cut.cpp), the rocks cut by it and their points
/// (cement_cut.cpp), the cement's points (cement_points.cpp), and the sample model with its
/// platens (cement_model.cpp). Each step writes its part of the CementSummary.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "geom/cement_geometry.hpp"
#include "geom/mesh.hpp"
#include "geom/point_sample.hpp"
#include "geom/sample_cylinder.hpp"
#include "pd/cement_sample.hpp"
#include "pd/model.hpp"
#include "pd/particles_from_surfaces.hpp"

namespace pd::cement_detail {

/// "0.0123 m": a length for a message.
std::string metres(double v);

/// One rock body of the sample: an input body kept whole (its points reused) or a piece of a
/// cut one (to be discretised).
struct RockBody {
  int source = -1;          ///< input body
  bool whole = true;
  geom::Mesh surface;
  std::string name;
  geom::PointSample points;  ///< pieces, and every rock under rediscretise_rocks
  /// A piece only a finer lattice could point, under drop_unresolved: it shapes the cement
  /// like any rock (bonds, clogs, thinning) and gets no body (sample_model).
  bool unresolved = false;
};

/// Whether a rock gets new points here: the cut pieces, and with rediscretise_rocks every rock.
inline bool repointed(const RockBody& r, const CementSampleOptions& opt) { return !r.whole || opt.rediscretise_rocks; }

/// surface_points, at a finer spacing (halved up to five times) for a body too small or thin
/// for the requested one (Mesh_3 then makes no tetrahedron, or the lattice no point).
/// @param[out] refined  incremented when the requested spacing failed (may be null)
geom::PointSample points_for(const geom::Mesh& m, ParticleOptions po, int* refined);

/// Removes the points whose top (z + radius) lies above ztop [m]; returns how many.
std::size_t clip_above(geom::PointSample& s, double ztop);

/// Appends point i of `from` to `to` (position, volume, radius, surface flag, normal).
void append_point(geom::PointSample& to, const geom::PointSample& from, std::size_t i);

/// Throws geom::InputError for options or a packing cement cannot cut a sample from (a scheme
/// other than none).
void check_cement_input(const Model& in, const CementSampleOptions& opt);

/// The sample cylinder in the packing: on the mould's axis (else the rocks' centroid), its
/// bottom z0 in the bed's dense interior (opt.truncate), else the whole packing. Writes the
/// summary's window fields (packing height, bed, mean size, sample_z0, rocks_in).
/// @param[in] in  the packing, #B rock bodies with surfaces
geom::SampleCylinder sample_cylinder(const Model& in, const CementSampleOptions& opt, CementSummary& sum);

/// A Brazilian disc's cylinder in the working frame (to_disc_frame): the disc (D × t, axis
/// along x in the packing) is placed as sample_cylinder places a vertical window of height D
/// and diameter sqrt(D² + t²), the vertical cylinder around the disc, on the mould's axis in
/// the bed's dense interior; the disc's centre is that window's. Writes the summary as
/// sample_cylinder does.
/// @param[in] in  the packing, in its own frame
geom::SampleCylinder disc_cylinder(const Model& in, const CementSampleOptions& opt, CementSummary& sum);

/// The working frame of a Brazilian disc: (x, y, z) → (y, z, x), a rotation that turns the
/// disc's axis (x) into the z axis the cut, the lattices and the cement's steps work along.
/// Moves the points, their normals and the body surfaces; the rest (materials, /packing) stays.
Model to_disc_frame(const Model& in);

/// The inverse of to_disc_frame, in place.
void from_disc_frame(Model& m);

/// The rocks cut by the sample cylinder.
struct CutRocks {
  std::vector<RockBody> rocks;         ///< in input body order, the pieces of a body together
  std::vector<geom::Mesh> subtract;    ///< the whole input surface of every body kept (the cement's holes)
};

/// Truncation of every rock by the cylinder (bodies independent: OpenMP, results joined in
/// body order); pieces under opt.min_piece_volume are dropped. Writes rocks_dropped,
/// rocks_inside, rocks_cut and rock_pieces.
/// @throws geom::InputError when no rock lies in the cylinder
CutRocks truncate_rocks(const Model& in, const CementSampleOptions& opt, const geom::SampleCylinder& cyl,
                        CementSummary& sum);

/// The options the rocks' and the cement's points share: opt.spacing, opt.rock_method, and a
/// lattice with a cube face on the sample's bottom.
ParticleOptions sample_particle_options(const CementSampleOptions& opt, const geom::SampleCylinder& cyl);

/// z [m] of the sample lattice's top layer, z0 + ⌊H/h⌋·h (and a rounding margin).
double lattice_top(const CementSampleOptions& opt, const geom::SampleCylinder& cyl);

/// Points of the repointed rocks (validated surfaces; OpenMP over rocks), then on a truncated
/// lattice sample their points above the lattice's top layer removed and the rocks left
/// without points dropped; with opt.drop_unresolved the pieces that needed a finer lattice
/// marked unresolved, kept for the cement's geometry and counted as dropped. Writes
/// points_above_top, rock_pieces_unresolved and corrects the rock counts.
/// @param[in,out] cut  truncate_rocks' result; rocks gain their points
/// @throws geom::InputError for a surface the cut made invalid, or no rock left
void discretise_rocks(CutRocks& cut, std::size_t B, const CementSampleOptions& opt, const ParticleOptions& po,
                      double grid_top, CementSummary& sum);

/// #solids point samples of the cement solids g (same rules as the rocks; a filled sample's
/// one solid from fill_points), clipped at the lattice top and thinned at the rocks
/// (opt.min_point_distance); a solid below opt.min_cement_body × spacing³ gets none, nor with
/// opt.drop_unresolved one that needed a finer lattice. Writes cement_bodies_refined,
/// cement_bodies_too_small, cement_bodies_unresolved, points_above_top, cement_points_thinned
/// and cement_points_in_rock.
/// @param[in] in        the packing (the whole rocks' points)
/// @param[in] rocks     the sample's rocks with their points (discretise_rocks)
/// @param[in] ci        the cement's input (its rocks and cylinder)
/// @param[in] grid_top  lattice_top [m]
std::vector<geom::PointSample> cement_points(const Model& in, const std::vector<RockBody>& rocks,
                                             const geom::CementInput& ci, const geom::CementGeometry& g,
                                             const CementSampleOptions& opt, const ParticleOptions& po,
                                             double grid_top, CementSummary& sum);

/// The sample: rocks, then cement (solids without points dropped), the close points thinned,
/// SampleInfo, then (wrap_sample) the platens and the bondable rock–cement pairs. Writes the
/// point counts and fractions of the summary. A Brazilian disc (opt.test) is made in the
/// working frame (to_disc_frame) and turned back into the packing's before its platens.
/// @param[in] cement_points  #solids, cement_points' result
Model sample_model(const Model& in, const std::vector<RockBody>& rocks, const geom::CementGeometry& g,
                   const std::vector<geom::PointSample>& cement_points, const geom::CementOptions& co,
                   const geom::SampleCylinder& cyl, const CementSampleOptions& opt, double grid_top,
                   CementSummary& sum);

}  // namespace pd::cement_detail
