#include "pd/cement_sample.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <numbers>
#include <random>
#include <sstream>
#include <unordered_map>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/fill_points.hpp"
#include "geom/surface_query.hpp"
#include "geom/truncate.hpp"
#include "geom/validate_surface.hpp"
#include "pd/bed_profile.hpp"
#include "pd/particles_from_surfaces.hpp"
#include "pd/thin_close_points.hpp"

namespace pd {

namespace {

using geom::InputError;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string metres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v << " m";
  return s.str();
}

std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
double u01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// One rock body of the sample: an input body kept whole (its points reused) or a piece of a
// cut one (to be discretised).
struct RockBody {
  int source = -1;          // input body
  bool whole = true;
  geom::Mesh surface;
  std::string name;
  geom::PointSample points;  // pieces, and every rock under rediscretise_rocks
};

Points to_points(const geom::PointSample& s) {
  Points p;
  p.x = s.x, p.volume = s.volume, p.radius = s.radius, p.surface = s.surface, p.normal = s.normal;
  p.body.assign(s.size(), 0);
  return p;
}

// Points of one input body (a copy, body index 0) whose extent along z, [z − r, z + r], lies
// in [zmin, zmax]; `outside` (if given) counts the body's points left out.
Points points_of(const Points& all, int body, double zmin = -INFINITY, double zmax = INFINITY,
                 std::size_t* outside = nullptr) {
  Points p;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all.body[i] != body) continue;
    const double z = all.x[3 * i + 2], r = all.radius[i];
    if (z - r < zmin || z + r > zmax) {
      if (outside) ++*outside;
      continue;
    }
    p.x.insert(p.x.end(), &all.x[3 * i], &all.x[3 * i] + 3);
    p.volume.push_back(all.volume[i]);
    p.radius.push_back(all.radius[i]);
    p.body.push_back(0);
    p.surface.push_back(all.surface[i]);
    p.normal.insert(p.normal.end(), &all.normal[3 * i], &all.normal[3 * i] + 3);
  }
  return p;
}

// surface_points, at a finer spacing (halved up to five times) for a body too small or thin
// for the requested one (Mesh_3 then makes no tetrahedron, or the lattice no point).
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

// Appends point i of `from` to `to` (position, volume, radius, surface flag, normal).
void append_point(geom::PointSample& to, const geom::PointSample& from, std::size_t i) {
  to.x.insert(to.x.end(), &from.x[3 * i], &from.x[3 * i] + 3);
  to.volume.push_back(from.volume[i]);
  to.radius.push_back(from.radius[i]);
  to.surface.push_back(from.surface[i]);
  to.normal.insert(to.normal.end(), &from.normal[3 * i], &from.normal[3 * i] + 3);
}

// Removes the points whose top (z + radius) lies above ztop; returns how many.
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

/// The input with its rock bodies' materials at `horizon` [m], before anything (the platens'
/// horizon among them) is derived from the materials.
Model with_rock_horizon(Model m, double horizon) {
  for (std::size_t b = 0; b < m.bodies.size(); ++b)
    if (m.bodies.kind[b] == static_cast<int>(BodyKind::rock))
      m.materials[static_cast<std::size_t>(m.bodies.material[b])].horizon = horizon;
  return m;
}

/// The sample's material rules: the rock bodies' s_c when one is given, and the rock–cement
/// bonds' s_c from the cement's (CementSampleOptions).
Model with_material_rules(Model m, const CementSampleOptions& opt) {
  if (opt.rock_critical_stretch >= 0)
    for (std::size_t b = 0; b < m.bodies.size(); ++b)
      if (m.bodies.kind[b] == static_cast<int>(BodyKind::rock))
        m.materials[static_cast<std::size_t>(m.bodies.material[b])].critical_stretch = opt.rock_critical_stretch;
  if (m.sample && opt.scheme != "none")
    m.sample->interface_critical_stretch = opt.interface_factor * opt.cement_material.critical_stretch;
  return m;
}

Model cement_geometry_sample(const Model& in, const CementSampleOptions& opt, CementSummary* summary);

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

Model cement_sample(const Model& in, const CementSampleOptions& opt, CementSummary* summary) {
  if (!(opt.interface_factor > 0 && opt.interface_factor <= 10))
    throw InputError((std::ostringstream() << "--interface-factor " << opt.interface_factor
                      << " must be in (0, 10]: the rock–cement bonds' s_c as a multiple of the cement's "
                         "(default 0.5)").str());
  if (!std::isfinite(opt.rock_critical_stretch))
    throw InputError("--rock-critical-stretch must be a finite number (≥ 0; 0 = unbreakable)");
  if (!std::isfinite(opt.rock_horizon))
    throw InputError("--rock-horizon must be a finite length in metres (> 0; 0: the packing's)");
  if (opt.rediscretise_rocks && opt.scheme == "none")
    throw InputError("--rediscretise-rocks re-points the rocks of a cemented sample; --scheme none keeps its "
                     "input's points: drop the option or choose a scheme");
  if (opt.cement.fill_voids && opt.scheme != "bonds")
    throw InputError("--fill-voids fills every void with cement, the paper's scheme 1 at 50 %: use it with --scheme "
                     "bonds, not " + opt.scheme);
  if (opt.cement.fill_voids && opt.cement_method != "lattice")
    throw InputError("--fill-voids puts the cement points on the sample's lattice (the points in the cylinder and in "
                     "no rock): use --cement-method lattice, not " + opt.cement_method);
  if (opt.rock_horizon > 0)
    return with_material_rules(cement_geometry_sample(with_rock_horizon(in, opt.rock_horizon), opt, summary), opt);
  return with_material_rules(cement_geometry_sample(in, opt, summary), opt);
}

namespace {

Model cement_geometry_sample(const Model& in, const CementSampleOptions& opt, CementSummary* summary) {
  CementSummary sum;
  auto log = [&](const std::string& line) {
    if (opt.log) opt.log(line);
  };
  if (opt.scheme == "none") {
    Model out = wrap_sample(in, opt.wrap);
    if (summary) *summary = sum;
    return out;
  }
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
  auto t0 = std::chrono::steady_clock::now();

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
  std::mt19937_64 rng(mix(mix(opt.seed) + 0x73616d70));  // "samp"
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

  // 1. Truncation (bodies independent: OpenMP, results joined in body order).
  log("truncating " + std::to_string(B) + " rocks by the " + metres(2 * cyl.radius) + " x " + metres(cyl.height) +
      " cylinder at z = " + metres(cyl.z0));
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
  std::vector<RockBody> rocks;
  std::vector<int> whole_index(B, -1);  // index into `subtract` of each input body kept
  std::vector<geom::Mesh> subtract;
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
    whole_index[b] = int(subtract.size());
    subtract.push_back(in.bodies.surface[b]);
  }
  if (rocks.empty()) throw InputError("no rock lies in the sample cylinder: check the packing's coordinates");
  // Bodies that get new points here: the cut pieces, and with rediscretise_rocks every rock.
  auto repointed = [&opt](const RockBody& r) { return !r.whole || opt.rediscretise_rocks; };
  ParticleOptions po;
  po.spacing = opt.spacing;
  po.method = opt.rock_method;
  // Lattices of the cut rocks and the cement share one grid with a cube face on the sample's
  // bottom: their end layers lie h/2 inside the cut planes together. (Each body on its own
  // grid left the ends ragged by up to h, and the platens first met a few points of one
  // body: measured on a smoke sample, the bottom platen touched a 21-point sliver.)
  po.lattice_origin = {cyl.cx, cyl.cy, cyl.z0};
  error.assign(rocks.size(), nullptr);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < rocks.size(); ++k) {
    if (!repointed(rocks[k])) continue;
    try {
      try {
        geom::validate_surface(rocks[k].surface, rocks[k].name);
      } catch (const InputError& e) {
        // Only a near-degenerate cut (the cylinder grazing a rock's vertex) can do this.
        if (rocks[k].whole) throw;
        throw InputError(std::string(e.what()) + " (the sample cylinder cut it badly: another --seed moves the sample)");
      }
      rocks[k].points = points_for(rocks[k].surface, po, nullptr);
    } catch (...) {
      error[k] = std::current_exception();
    }
  }
  for (auto& e : error)
    if (e) std::rethrow_exception(e);
  // The lattice's top layer: the sample's H is rarely a whole number of spacings, so the
  // coarse bodies end at z0 + ⌊H/h⌋·h, and only a body discretised at a finer spacing has
  // points above. A few such points of a fragment held the top platen off the sample (a
  // quickstart clogs sample carried no load until 1.6 % strain): they are removed, and a
  // piece left without points is dropped like a sliver.
  const double grid_top = cyl.z0 + std::floor(cyl.height / opt.spacing + 1e-9) * opt.spacing + 1e-9 * opt.spacing;
  if (opt.truncate && opt.rock_method == "lattice") {
    std::vector<RockBody> left;
    std::vector<int> pieces_left(B, 0), pieces_before(B, 0);
    for (auto& r : rocks) {
      if (repointed(r)) {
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
    for (std::size_t b = 0; b < B; ++b)
      if (pieces_before[b] > 0 && pieces_left[b] == 0) --sum.rocks_cut, ++sum.rocks_dropped;
    rocks = std::move(left);
    if (rocks.empty()) throw InputError("no rock lies in the sample cylinder: check the packing's coordinates");
  }
  sum.seconds_truncate = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();

  // 2. Cement.
  geom::CementInput ci;
  for (const auto& r : rocks) ci.rocks.push_back(r.surface);
  ci.subtract = subtract;
  ci.cylinder = cyl;
  geom::CementOptions co = opt.cement;
  co.scheme = opt.scheme;
  co.seed = opt.seed;
  log("scheme " + opt.scheme + (co.fill_voids ? " (every void filled)" : "") + ", " + std::to_string(rocks.size()) +
      " rock bodies");
  sum.geometry = geom::cement_geometry(ci, co);
  const geom::CementGeometry& g = sum.geometry;
  sum.seconds_cement = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();

  // 3. Points of the cement (same rules as the rocks). A filled sample's one solid is the
  // cylinder with the rocks as cavities, which overlapping rocks make self-intersect: its
  // points are the lattice points in the cylinder and in no rock (fill_points), directly.
  log("discretising " + std::to_string(g.solids.size()) + " cement bodies (" + opt.cement_method + ")");
  ParticleOptions pc = po;
  pc.method = opt.cement_method;
  std::vector<geom::PointSample> cement_points(g.solids.size());
  std::vector<int> refined(g.solids.size(), 0);
  if (co.fill_voids) {
    cement_points.front() = geom::fill_points(ci.rocks, cyl, {opt.spacing, po.lattice_origin});
  } else {
    error.assign(g.solids.size(), nullptr);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t c = 0; c < g.solids.size(); ++c) {
      try {
        cement_points[c] = points_for(g.solids[c], pc, &refined[c]);
      } catch (...) {
        error[c] = std::current_exception();
      }
    }
    for (auto& e : error)
      if (e) std::rethrow_exception(e);
  }
  for (int r : refined) sum.cement_bodies_refined += r;
  if (opt.truncate && opt.cement_method == "lattice")
    for (auto& cp : cement_points) sum.points_above_top += clip_above(cp, grid_top);
  if (opt.min_point_distance > 0) {
    // Thinning at the interface: cement points closer than d to a rock point are removed and
    // their volume is shared by the body's other points (mass kept). A body keeps at least
    // its point farthest from the rocks.
    const double d = opt.min_point_distance * opt.spacing;
    std::vector<double> rx;
    for (const auto& r : rocks) {
      if (!r.whole) rx.insert(rx.end(), r.points.x.begin(), r.points.x.end());
      else
        for (std::size_t i = 0; i < in.points.size(); ++i)
          if (in.points.body[i] == r.source) rx.insert(rx.end(), &in.points.x[3 * i], &in.points.x[3 * i] + 3);
    }
    auto cell = [&](const double* p, int k) { return static_cast<long long>(std::floor(p[k] / d)); };
    auto key = [](long long i, long long j, long long k) { return (i * 73856093LL) ^ (j * 19349663LL) ^ (k * 83492791LL); };
    std::unordered_multimap<long long, std::size_t> grid;
    grid.reserve(rx.size() / 3);
    for (std::size_t i = 0; i < rx.size() / 3; ++i) grid.emplace(key(cell(&rx[3 * i], 0), cell(&rx[3 * i], 1), cell(&rx[3 * i], 2)), i);
    auto nearest = [&](const double* p) {
      double best = INFINITY;
      const long long ci = cell(p, 0), cj = cell(p, 1), ck = cell(p, 2);
      for (long long a = -1; a <= 1; ++a)
        for (long long b = -1; b <= 1; ++b)
          for (long long c = -1; c <= 1; ++c) {
            auto range = grid.equal_range(key(ci + a, cj + b, ck + c));
            for (auto it = range.first; it != range.second; ++it) {
              const double* q = &rx[3 * it->second];
              best = std::min(best, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
            }
          }
      return best;
    };
    for (auto& cp : cement_points) {
      std::vector<double> dist(cp.size());
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < cp.size(); ++i) dist[i] = nearest(&cp.x[3 * i]);
      geom::PointSample kept;
      double total = 0, left = 0;
      for (std::size_t i = 0; i < cp.size(); ++i) {
        total += cp.volume[i];
        if (dist[i] < d) {
          ++sum.cement_points_thinned;
          continue;
        }
        append_point(kept, cp, i);
        left += cp.volume[i];
      }
      if (kept.size() == 0) {  // a sliver wholly within d of the rocks: dropped below
        cp = std::move(kept);
        continue;
      }
      for (double& v : kept.volume) v *= total / left;
      kept.volume_correction = cp.volume_correction * total / left;
      kept.uncorrected_volume_error = cp.uncorrected_volume_error;
      cp = std::move(kept);
    }
  }
  {
    const geom::SurfaceQuery rock_query(ci.rocks);
    for (const auto& s : cement_points) {
      std::size_t bad = 0;
#pragma omp parallel for reduction(+ : bad)
      for (std::size_t i = 0; i < s.size(); ++i) bad += rock_query.inside(&s.x[3 * i]) >= 0;
      sum.cement_points_in_rock += bad;
    }
  }

  // 4. The model: rocks, then cement, then (wrap_sample) the platens.
  Model m;
  m.info = in.info;
  m.info.stage = Stage::sample;
  m.materials = in.materials;
  const int cement_material = m.add_material(opt.cement_material);
  if (in.packing) {
    m.packing = in.packing;
    m.packing->rotation.clear(), m.packing->translation.clear(), m.packing->contact_force.clear();
  }
  auto add_body = [&](int kind, int material, const std::string& name, const geom::Mesh& surface, double correction,
                      const Points& p, int source) {
    const int body = static_cast<int>(m.bodies.size());
    m.bodies.kind.push_back(kind);
    m.bodies.material.push_back(material);
    m.bodies.name.push_back(name);
    m.bodies.surface.push_back(surface);
    m.bodies.volume_correction.push_back(correction);
    m.points.append(p, body);
    if (m.packing) {
      const auto& pk = *in.packing;
      if (source >= 0 && pk.rotation.size() == 4 * B) {
        m.packing->rotation.insert(m.packing->rotation.end(), &pk.rotation[4 * source], &pk.rotation[4 * source] + 4);
        m.packing->translation.insert(m.packing->translation.end(), &pk.translation[3 * source],
                                      &pk.translation[3 * source] + 3);
      } else {
        m.packing->rotation.insert(m.packing->rotation.end(), {1.0, 0.0, 0.0, 0.0});
        m.packing->translation.insert(m.packing->translation.end(), {0.0, 0.0, 0.0});
      }
    }
  };
  double rock_total = 0;
  // A whole rock's lattice is its own: its points may reach past the sample grid's end
  // layers, where the platens would seat on them alone (step 1).
  const bool clip_whole = opt.truncate && (opt.rock_method == "lattice" || opt.cement_method == "lattice");
  const double z_bottom = cyl.z0 - 1e-9 * opt.spacing;
  for (const auto& r : rocks) {
    rock_total += geom::enclosed_volume(r.surface);
    if (!repointed(r)) {
      // A rock left without points would leave its hole in the cement: kept as it is (one
      // thinner than a spacing has no lattice points anyway).
      std::size_t outside = 0;
      Points p = clip_whole ? points_of(in.points, r.source, z_bottom, grid_top, &outside)
                            : points_of(in.points, r.source);
      if (p.size() == 0) p = points_of(in.points, r.source);
      else sum.whole_rock_points_clipped += outside;
      sum.rock_points += p.size();
      add_body(int(BodyKind::rock), in.bodies.material[r.source], r.name, r.surface,
               in.bodies.volume_correction[r.source], p, r.source);
    } else {
      sum.rock_points += r.points.size();
      add_body(int(BodyKind::rock), in.bodies.material[r.source], r.name, r.surface, r.points.volume_correction,
               to_points(r.points), r.source);
    }
  }
  std::vector<int> cement_body(g.solids.size(), -1);  // model body of each solid (-1: dropped)
  double cement_total = 0;
  for (std::size_t c = 0; c < g.solids.size(); ++c) {
    if (cement_points[c].size() == 0) {
      sum.cement_volume_dropped += g.volume[c];
      continue;
    }
    cement_body[c] = static_cast<int>(m.bodies.size());
    cement_total += g.volume[c];
    sum.cement_points += cement_points[c].size();
    add_body(int(BodyKind::cement), cement_material, "cement#" + std::to_string(c + 1), g.solids[c],
             cement_points[c].volume_correction, to_points(cement_points[c]), -1);
  }
  // Rocks of the packing that touch (and cement bodies that touch each other) have points as
  // close as the cement's were to the rocks: the same gap for them (thin_close_points.hpp).
  if (opt.min_point_distance > 0) sum.points_thinned = thin_close_points(m, opt.min_point_distance * opt.spacing);
  if (m.packing) m.packing->contact_force.assign(3 * m.points.size(), 0.0);
  sum.cement_bodies = static_cast<int>(m.bodies.size()) - static_cast<int>(rocks.size());

  SampleInfo s;
  s.scheme = opt.scheme;
  s.target_cement_fraction = co.cement_fraction;
  s.cement_fraction = cement_total / cyl.volume();
  s.rock_fraction = rock_total / cyl.volume();
  s.void_fraction = 1.0 - s.rock_fraction - s.cement_fraction;
  if (co.fill_voids) s.void_fraction = 0;  // cement + rock = the cylinder, rounding aside
  s.axis = {0, 0, 1};
  s.center = {cyl.cx, cyl.cy, cyl.z0 + 0.5 * cyl.height};
  s.diameter = 2 * cyl.radius;
  s.height = cyl.height;
  s.seed = opt.seed;
  m.sample = s;
  sum.rock_fraction = s.rock_fraction, sum.cement_fraction = s.cement_fraction, sum.void_fraction = s.void_fraction;
  WrapOptions wrap = opt.wrap;
  // Lattice samples: the platens on the sample's grid and spacing (the median V^(1/3) can be
  // a thinned body's, whose volumes were scaled).
  if (po.method == "lattice" || opt.cement_method == "lattice") {
    wrap.grid_origin = {cyl.cx, cyl.cy};
    if (wrap.spacing <= 0) wrap.spacing = opt.spacing;
  }
  m = wrap_sample(m, wrap);
  // Bondable pairs: rock–cement bodies whose surfaces meet (the Booleans' interfaces), which
  // point proximity (wrap_sample's estimate) can miss where tet points lie deep.
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t c = 0; c < g.solids.size(); ++c)
    if (cement_body[c] >= 0)
      for (int k = g.touch_offset[c]; k < g.touch_offset[c + 1]; ++k) pairs.emplace_back(g.touch_rock[k], cement_body[c]);
  std::sort(pairs.begin(), pairs.end());
  m.sample->bondable_pairs.clear();
  for (auto [a, b] : pairs) m.sample->bondable_pairs.insert(m.sample->bondable_pairs.end(), {a, b});
  sum.seconds_points = seconds_since(t0);
  if (summary) *summary = std::move(sum);
  return m;
}

}  // namespace

}  // namespace pd
