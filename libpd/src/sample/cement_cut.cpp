// The first steps of cement_sample (cement_steps.hpp; docs/cement.md): the checks of the
// input, the sample cylinder in the packing, the rocks cut by it and their points.
#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <random>
#include <sstream>

#include "cement_steps.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/splitmix64.hpp"
#include "geom/truncate.hpp"
#include "geom/validate_surface.hpp"
#include "pd/bed_profile.hpp"

namespace pd::cement_detail {

namespace {

using geom::InputError;

double u01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The sample's bottom z0: uniform over the dense interior of the bed over the sample's disc
// (dense_interior: one d̄ above the bed's lower edge — the floor for a poured bed — and one d̄
// below its top, from the rock fraction by height on a lattice of d̄/20, measured from the
// rocks' lowest point zlo) when that interior holds the height H; else centred on the
// interior, within the bed, and summary.window_in_dense false. The old rule (uniform between
// the floor and V_rock / (π D_mould²/4 · φ_central)) ignored where the bed is loose
// (docs/cement.md, "Cut window").
double place_window(const std::vector<geom::Mesh>& rocks, const geom::SampleCylinder& cyl, double floor, double zlo,
                    double zhi, double mean_size, std::mt19937_64& rng, CementSummary& sum) {
  const double h = mean_size / 20;
  ProfileGrid grid;
  grid.cx = cyl.cx, grid.cy = cyl.cy, grid.radius = cyl.radius;
  grid.bottom = zlo, grid.top = zhi;
  grid.dr = cyl.radius, grid.dz = h;
  const DenseInterior d = dense_interior(bed_profile(rocks, grid, h).by_height(), zlo, h, mean_size);
  sum.packing_height = d.surface - floor;
  sum.bed_base = d.base, sum.bed_surface = d.surface;
  sum.dense_bottom = d.bottom, sum.dense_top = d.top, sum.bed_plateau = d.plateau;
  if (cyl.height > d.surface - d.base)
    throw InputError("sample height " + metres(cyl.height) + " exceeds the packing's " + metres(d.surface - d.base) +
                     ": lower --height or pack more particles");
  const double lo = d.bottom, hi = d.top - cyl.height;
  sum.window_in_dense = hi >= lo;
  if (sum.window_in_dense) return lo + u01(rng) * (hi - lo);
  return std::clamp(0.5 * (d.bottom + d.top - cyl.height), d.base, d.surface - cyl.height);
}

}  // namespace

std::string metres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v << " m";
  return s.str();
}

geom::PointSample points_for(const geom::Mesh& m, ParticleOptions po, int* refined) {
  for (int k = 0;; ++k) {
    try {
      return surface_points(m, po);
    } catch (const InputError&) {
      if (k == 5) throw;
      po.spacing *= 0.5;
      if (k == 0 && refined) ++*refined;
    }
  }
}

void append_point(geom::PointSample& to, const geom::PointSample& from, std::size_t i) {
  to.x.insert(to.x.end(), &from.x[3 * i], &from.x[3 * i] + 3);
  to.volume.push_back(from.volume[i]);
  to.radius.push_back(from.radius[i]);
  to.surface.push_back(from.surface[i]);
  to.normal.insert(to.normal.end(), &from.normal[3 * i], &from.normal[3 * i] + 3);
}

std::size_t clip_above(geom::PointSample& s, double ztop) {
  geom::PointSample kept;
  kept.volume_correction = s.volume_correction;
  kept.uncorrected_volume_error = s.uncorrected_volume_error;
  kept.moved_inside = s.moved_inside;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.x[3 * i + 2] + s.radius[i] > ztop) continue;
    append_point(kept, s, i);
  }
  const std::size_t removed = s.size() - kept.size();
  s = std::move(kept);
  return removed;
}

void check_cement_input(const Model& in, const CementSampleOptions& opt) {
  if (opt.scheme != "bonds" && opt.scheme != "clogs" && opt.scheme != "clogs-defects")
    throw InputError("--scheme '" + opt.scheme + "': use none, bonds, clogs or clogs-defects");
  if (!(opt.diameter > 0) || !(opt.height > 0) || !std::isfinite(opt.diameter) || !std::isfinite(opt.height))
    throw InputError("--diameter and --height must be positive lengths in metres");
  if (!(opt.spacing > 0) || !std::isfinite(opt.spacing))
    throw InputError("--spacing must be a positive length in metres");
  if (opt.cement_method != "tet" && opt.cement_method != "lattice")
    throw InputError("--cement-method '" + opt.cement_method + "': use tet or lattice");
  if (opt.rock_method != "tet" && opt.rock_method != "lattice")
    throw InputError("--rock-method '" + opt.rock_method + "': use tet or lattice");
  if (!(opt.min_cement_body >= 0) || !(opt.min_cement_body < 1))
    throw InputError("--min-cement-body " + std::to_string(opt.min_cement_body) +
                     " must be in [0, 1) (a share of spacing³; 0 keeps every cement body)");
  const std::size_t B = in.bodies.size();
  if (B == 0) throw InputError("the packing has no bodies");
  for (std::size_t b = 0; b < B; ++b) {
    if (in.bodies.kind[b] != static_cast<int>(BodyKind::rock))
      throw InputError("body " + in.bodies.name[b] + " is not a rock (kind " + std::to_string(in.bodies.kind[b]) +
                       "): cement a packing of rocks, not a sample");
    if (in.bodies.surface[b].num_faces() == 0)
      throw InputError("body " + in.bodies.name[b] + " has no surface: cement needs the rocks' surfaces "
                       "(/bodies/surface), as mesh2points and pack write them");
  }
}

geom::SampleCylinder sample_cylinder(const Model& in, const CementSampleOptions& opt, CementSummary& sum) {
  const std::size_t B = in.bodies.size();
  // The mould: pack's cylinder about the z axis, else the rocks' own extent.
  std::vector<double> rock_volume(B);
  double V = 0, zlo = INFINITY, zhi = -INFINITY;
  for (std::size_t b = 0; b < B; ++b) {
    rock_volume[b] = geom::enclosed_volume(in.bodies.surface[b]);
    V += rock_volume[b];
    const auto& s = in.bodies.surface[b];
    for (std::size_t v = 0; v < s.num_vertices(); ++v) zlo = std::min(zlo, s.V[3 * v + 2]), zhi = std::max(zhi, s.V[3 * v + 2]);
  }
  double cx = 0, cy = 0, mould = 0, floor = zlo;
  if (in.packing && in.packing->mould_diameter > 0) {
    mould = in.packing->mould_diameter;
    floor = std::min(zlo, in.packing->mould_floor_z);
  } else {
    double w = 0;
    for (std::size_t i = 0; i < in.points.size(); ++i)
      cx += in.points.volume[i] * in.points.x[3 * i], cy += in.points.volume[i] * in.points.x[3 * i + 1],
          w += in.points.volume[i];
    if (w > 0) cx /= w, cy /= w;
    for (const auto& s : in.bodies.surface)
      for (std::size_t v = 0; v < s.num_vertices(); ++v)
        mould = std::max(mould, 2 * std::hypot(s.V[3 * v] - cx, s.V[3 * v + 1] - cy));
  }
  geom::SampleCylinder cyl;
  cyl.segments = opt.cylinder_segments;
  cyl.cx = cx, cyl.cy = cy;
  std::mt19937_64 rng(geom::splitmix64(geom::splitmix64(opt.seed) + 0x73616d70));  // "samp"
  cyl.phase = 2 * std::numbers::pi / cyl.segments * u01(rng);
  if (opt.truncate) {
    if (opt.diameter > mould * (1 + 1e-9))
      throw InputError("sample diameter " + metres(opt.diameter) + " exceeds the packing's " + metres(mould) +
                       ": lower --diameter to at most the mould diameter");
    cyl.radius = 0.5 * opt.diameter;
    cyl.height = opt.height;
    double mean_size = 0;
    for (double v : rock_volume) mean_size += std::cbrt(6 * v / std::numbers::pi);
    mean_size /= static_cast<double>(B);
    sum.mean_size = mean_size;
    sum.mould_diameter = mould;
    // On the mould's axis, where the bed is densest (the layer along a wall, or along the free
    // side of a bed held off the wall, is loose over about d̄); along it, inside the bed's dense
    // interior over the sample's own disc (place_window; docs/cement.md, "Cut window").
    cyl.z0 = place_window(in.bodies.surface, cyl, floor, zlo, zhi, mean_size, rng, sum);
  } else {
    cyl.radius = 0.5 * mould;
    cyl.z0 = zlo;
    cyl.height = zhi - zlo;
    sum.packing_height = cyl.height;
  }
  sum.sample_z0 = cyl.z0;
  sum.rocks_in = static_cast<int>(B);
  return cyl;
}

geom::SampleCylinder disc_cylinder(const Model& in, const CementSampleOptions& opt, CementSummary& sum) {
  CementSampleOptions window = opt;
  window.diameter = std::hypot(opt.diameter, opt.thickness);
  window.height = opt.diameter;
  const geom::SampleCylinder w = sample_cylinder(in, window, sum);
  // The disc's centre in the packing, then its cylinder in the working frame (y, z, x).
  const double c[3] = {w.cx, w.cy, w.z0 + 0.5 * opt.diameter};
  geom::SampleCylinder cyl = w;
  cyl.radius = 0.5 * opt.diameter;
  cyl.height = opt.thickness;
  cyl.cx = c[1], cyl.cy = c[2], cyl.z0 = c[0] - 0.5 * opt.thickness;
  return cyl;
}

namespace {

// The positions, normals and surfaces of m turned by (x, y, z) → (y, z, x), or back.
void turn_model(Model& m, bool back) {
  auto turn = [back](double* v) {
    const double a = v[0], b = v[1], c = v[2];
    if (back) v[0] = c, v[1] = a, v[2] = b;
    else v[0] = b, v[1] = c, v[2] = a;
  };
  for (std::size_t i = 0; i < m.points.size(); ++i) turn(&m.points.x[3 * i]), turn(&m.points.normal[3 * i]);
  for (auto& surface : m.bodies.surface)
    for (std::size_t v = 0; v < surface.num_vertices(); ++v) turn(&surface.V[3 * v]);
}

}  // namespace

Model to_disc_frame(const Model& in) {
  Model m = in;
  turn_model(m, false);
  return m;
}

void from_disc_frame(Model& m) { turn_model(m, true); }

CutRocks truncate_rocks(const Model& in, const CementSampleOptions& opt, const geom::SampleCylinder& cyl,
                        CementSummary& sum) {
  const std::size_t B = in.bodies.size();
  std::vector<geom::TruncateResult> cut(B);
  std::vector<std::exception_ptr> error(B);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t b = 0; b < B; ++b) {
    try {
      if (opt.truncate) cut[b] = geom::truncate_to_cylinder(in.bodies.surface[b], cyl);
      else cut[b].pieces = {in.bodies.surface[b]};
    } catch (...) {
      error[b] = std::current_exception();
    }
  }
  for (auto& e : error)
    if (e) std::rethrow_exception(e);
  CutRocks out;
  std::vector<RockBody>& rocks = out.rocks;
  for (std::size_t b = 0; b < B; ++b) {
    const auto& r = cut[b];
    if (r.status == geom::Truncation::outside) {
      ++sum.rocks_dropped;
      continue;
    }
    if (r.status == geom::Truncation::inside) {
      ++sum.rocks_inside;
      rocks.push_back({int(b), true, r.pieces.front(), in.bodies.name[b], {}});
    } else {
      int kept = 0;
      for (const auto& piece : r.pieces) {
        if (geom::enclosed_volume(piece) < opt.min_piece_volume) continue;
        const std::string suffix = r.pieces.size() > 1 ? "#cut" + std::to_string(++kept) : (++kept, "#cut");
        rocks.push_back({int(b), false, piece, in.bodies.name[b] + suffix, {}});
      }
      if (kept == 0) {
        ++sum.rocks_dropped;
        continue;
      }
      ++sum.rocks_cut;
      sum.rock_pieces += kept;
    }
    out.subtract.push_back(in.bodies.surface[b]);
  }
  if (rocks.empty()) throw InputError("no rock lies in the sample cylinder: check the packing's coordinates");
  return out;
}

ParticleOptions sample_particle_options(const CementSampleOptions& opt, const geom::SampleCylinder& cyl) {
  ParticleOptions po;
  po.spacing = opt.spacing;
  po.method = opt.rock_method;
  // Lattices of the cut rocks and the cement share one grid with a cube face on the sample's
  // bottom: their end layers lie h/2 inside the cut planes together. (Each body on its own
  // grid left the ends ragged by up to h, and the platens first met a few points of one
  // body: measured on a smoke sample, the bottom platen touched a 21-point sliver.)
  po.lattice_origin = {cyl.cx, cyl.cy, cyl.z0};
  return po;
}

double lattice_top(const CementSampleOptions& opt, const geom::SampleCylinder& cyl) {
  // The sample's H is rarely a whole number of spacings, so the coarse bodies end at
  // z0 + ⌊H/h⌋·h, and only a body discretised at a finer spacing has points above.
  return cyl.z0 + std::floor(cyl.height / opt.spacing + 1e-9) * opt.spacing + 1e-9 * opt.spacing;
}

namespace {

// A cut rock whose every piece went (pieces_before[b] > 0, pieces_left[b] == 0) is dropped.
void count_emptied_rocks(const std::vector<int>& pieces_before, const std::vector<int>& pieces_left,
                         CementSummary& sum) {
  for (std::size_t b = 0; b < pieces_before.size(); ++b)
    if (pieces_before[b] > 0 && pieces_left[b] == 0) --sum.rocks_cut, ++sum.rocks_dropped;
}

}  // namespace

void discretise_rocks(CutRocks& cut, std::size_t B, const CementSampleOptions& opt, const ParticleOptions& po,
                      double grid_top, CementSummary& sum) {
  std::vector<RockBody>& rocks = cut.rocks;
  std::vector<std::exception_ptr> error(rocks.size(), nullptr);
  std::vector<int> refined(rocks.size(), 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < rocks.size(); ++k) {
    if (!repointed(rocks[k], opt)) continue;
    try {
      try {
        geom::validate_surface(rocks[k].surface, rocks[k].name);
      } catch (const InputError& e) {
        // Only a near-degenerate cut (the cylinder grazing a rock's vertex) can do this.
        if (rocks[k].whole) throw;
        throw InputError(std::string(e.what()) + " (the sample cylinder cut it badly: another --seed moves the sample)");
      }
      rocks[k].points = points_for(rocks[k].surface, po, &refined[k]);
    } catch (...) {
      error[k] = std::current_exception();
    }
  }
  for (auto& e : error)
    if (e) std::rethrow_exception(e);
  // A piece that only a finer lattice could point is below the resolution. Under
  // drop_unresolved it still shapes the cement (which rocks bond, and where the clogs' centres
  // fall among the void lattice's points, depend on every rock: dropping it before the cement
  // moved the clogs of the whole sample), and gets no body: its space is left void.
  if (opt.drop_unresolved)
    for (std::size_t k = 0; k < rocks.size(); ++k) rocks[k].unresolved = !rocks[k].whole && refined[k];
  // The lattice's top layer (lattice_top): a few points above it of a fragment held the top
  // platen off the sample (a quickstart clogs sample carried no load until 1.6 % strain):
  // they are removed, and a piece left without points is dropped like a sliver.
  if (opt.truncate && opt.rock_method == "lattice") {
    std::vector<RockBody> left;
    std::vector<int> pieces_left(B, 0), pieces_before(B, 0);
    for (auto& r : rocks) {
      if (repointed(r, opt)) {
        sum.points_above_top += clip_above(r.points, grid_top);
        if (r.whole && r.points.size() == 0) {
          --sum.rocks_inside, ++sum.rocks_dropped;
          continue;
        }
      }
      if (!r.whole) {
        ++pieces_before[r.source];
        if (r.points.size() == 0) {
          --sum.rock_pieces;
          continue;
        }
        ++pieces_left[r.source];
      }
      left.push_back(std::move(r));
    }
    count_emptied_rocks(pieces_before, pieces_left, sum);
    rocks = std::move(left);
    if (rocks.empty()) throw InputError("no rock lies in the sample cylinder: check the packing's coordinates");
  }
  // The unresolved pieces left after the clip are counted as dropped.
  if (opt.drop_unresolved) {
    std::vector<int> pieces_left(B, 0), pieces_before(B, 0);
    for (const auto& r : rocks) {
      if (r.whole) continue;
      ++pieces_before[r.source];
      if (r.unresolved) ++sum.rock_pieces_unresolved, --sum.rock_pieces;
      else ++pieces_left[r.source];
    }
    count_emptied_rocks(pieces_before, pieces_left, sum);
  }
}

}  // namespace pd::cement_detail
