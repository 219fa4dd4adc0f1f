#include "pd/wrap_sample.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geom/cylinder_mesh.hpp"
#include "geom/error.hpp"
#include "pd/touching_bodies.hpp"

namespace pd {

namespace {

using geom::InputError;

/// Extents of the sample: from the body surfaces where present, else from points ± radius.
struct Extent {
  double cx = 0, cy = 0;     // vertical axis through the centroid
  double radius = 0;         // largest radial distance from that axis
  double zmin = 0, zmax = 0;
};

/// Calls take(x, y, z, r) for what bounds the model: the body surfaces' vertices (r = 0)
/// where every body has one, else the points with their radii.
template <class Take>
void for_each_bound(const Model& m, Take&& take) {
  const auto& p = m.points;
  bool surfaces = true;
  for (const auto& s : m.bodies.surface) surfaces = surfaces && s.num_faces() > 0;
  if (surfaces) {
    for (const auto& s : m.bodies.surface)
      for (std::size_t v = 0; v < s.num_vertices(); ++v) take(s.V[3 * v], s.V[3 * v + 1], s.V[3 * v + 2], 0);
  } else {
    for (std::size_t i = 0; i < p.size(); ++i) take(p.x[3 * i], p.x[3 * i + 1], p.x[3 * i + 2], p.radius[i]);
  }
}

Extent measure(const Model& m) {
  const auto& p = m.points;
  Extent e;
  double vol = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.cx += p.volume[i] * p.x[3 * i];
    e.cy += p.volume[i] * p.x[3 * i + 1];
    vol += p.volume[i];
  }
  e.cx /= vol;
  e.cy /= vol;
  e.zmin = INFINITY;
  e.zmax = -INFINITY;
  auto take = [&](double x, double y, double z, double r) {
    e.radius = std::max(e.radius, std::hypot(x - e.cx, y - e.cy) + r);
    e.zmin = std::min(e.zmin, z - r);
    e.zmax = std::max(e.zmax, z + r);
  };
  for_each_bound(m, take);
  return e;
}

double median_spacing(const Points& p) {
  std::vector<double> h(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) h[i] = std::cbrt(p.volume[i]);
  std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
  return h[h.size() / 2];
}

/// Lattice disc of spacing h, radius R about (cx, cy), between z0 and z0 + T (T a multiple
/// of h), its cube corners on (gx + i h, gy + j h).
Points disc_points(double cx, double cy, double R, double z0, double T, double h, int body, double gx, double gy) {
  Points d;
  const int nz = std::max(1, static_cast<int>(std::lround(T / h)));
  const int nr = static_cast<int>(std::ceil(R / h)) + 1;
  // Grid offset of the disc's centre: points at cx + ox + (i + ½) h.
  const double ox = (gx - cx) - h * std::round((gx - cx) / h), oy = (gy - cy) - h * std::round((gy - cy) / h);
  for (int k = 0; k < nz; ++k)
    for (int j = -nr; j < nr; ++j)
      for (int i = -nr; i < nr; ++i) {
        const double x = ox + (i + 0.5) * h, y = oy + (j + 0.5) * h, z = z0 + (k + 0.5) * h;
        const double r = std::hypot(x, y);
        if (r > R) continue;  // cell centres inside the disc: area ≈ π R² on average
        d.x.insert(d.x.end(), {cx + x, cy + y, z});
        d.volume.push_back(h * h * h);
        d.radius.push_back(0.5 * h);
        d.body.push_back(body);
        // Surface points: within one spacing of a face; normal towards the nearest face.
        const double to_bottom = z - z0, to_top = z0 + nz * h - z, to_side = R - r;
        const double nearest = std::min({to_bottom, to_top, to_side});
        const bool surf = nearest < h;
        d.surface.push_back(surf ? 1 : 0);
        if (!surf) d.normal.insert(d.normal.end(), {0.0, 0.0, 0.0});
        else if (nearest == to_side) d.normal.insert(d.normal.end(), {x / r, y / r, 0.0});
        else if (nearest == to_bottom) d.normal.insert(d.normal.end(), {0.0, 0.0, -1.0});
        else d.normal.insert(d.normal.end(), {0.0, 0.0, 1.0});
      }
  return d;
}


/// The rock and cement volume fractions of a body as it is, of the nominal volume [m³].
void body_fractions(const Model& in, double total, SampleInfo& s) {
  double rock = 0, cement = 0;
  for (std::size_t i = 0; i < in.points.size(); ++i)
    (in.bodies.kind[in.points.body[i]] == static_cast<int>(BodyKind::cement) ? cement : rock) += in.points.volume[i];
  s.rock_fraction = rock / total;
  s.cement_fraction = cement / total;
  s.void_fraction = 1.0 - s.rock_fraction - s.cement_fraction;
}

/// The input as a cylinder along z: D from the largest radial extent, H₀ the extent in z.
SampleInfo measured_cylinder(const Model& in, const Extent& e) {
  SampleInfo s;
  s.scheme = "none";
  s.diameter = 2.0 * e.radius;
  s.height = e.zmax - e.zmin;
  s.center = {e.cx, e.cy, 0.5 * (e.zmin + e.zmax)};
  body_fractions(in, std::numbers::pi * 0.25 * s.diameter * s.diameter * s.height, s);
  return s;
}

/// The input as a Brazilian disc, its axis along x through the centre of its extent in y and z
/// (a disc's exactly; the points' centroid of a lattice can lie a fraction of a spacing off
/// it): D from the largest distance from that axis, t the extent in x, H₀ the extent in z (the
/// loaded diameter). Extents from the body surfaces where present, else from points ± radius.
/// @throws geom::InputError for a body thicker along x than across (not a disc on its edge)
SampleInfo measured_disc(const Model& in) {
  std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for_each_bound(in, [&](double x, double y, double z, double r) {
    const double p[3] = {x, y, z};
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c] - r), hi[c] = std::max(hi[c], p[c] + r);
  });
  const double cy = 0.5 * (lo[1] + hi[1]), cz = 0.5 * (lo[2] + hi[2]);
  double radius = 0;
  for_each_bound(in, [&](double, double y, double z, double r) { radius = std::max(radius, std::hypot(y - cy, z - cz) + r); });
  SampleInfo s;
  s.scheme = "none";
  s.test = "brazilian";
  s.diameter = 2.0 * radius;
  s.thickness = hi[0] - lo[0];
  s.height = hi[2] - lo[2];
  s.center = {0.5 * (lo[0] + hi[0]), cy, cz};
  if (!(s.thickness <= s.diameter))
    throw InputError("--test brazilian: the input is " + std::to_string(s.thickness) + " m thick along x but " +
                     std::to_string(s.diameter) + " m across: a Brazilian disc lies on its edge with its axis along "
                     "x and t <= D (rockgen --disc D:t makes one)");
  body_fractions(in, std::numbers::pi * 0.25 * s.diameter * s.diameter * s.thickness, s);
  return s;
}

}  // namespace

Model wrap_sample(const Model& in, const WrapOptions& opt) {
  if (in.points.size() == 0) throw InputError("the model has no points: nothing to load");
  if (opt.platen_mode != "body" && opt.platen_mode != "rigid")
    throw InputError("platen mode '" + opt.platen_mode + "': use body or rigid");
  if (!(opt.platen_thickness > 0)) throw InputError("--platen-thickness must be positive");
  if (opt.platen_diameter < 0 || opt.spacing < 0 || !std::isfinite(opt.platen_diameter) ||
      !std::isfinite(opt.spacing))
    throw InputError("--platen-diameter and --spacing must be ≥ 0 (0 = automatic)");
  for (int k : in.bodies.kind)
    if (k == static_cast<int>(BodyKind::platen))
      throw InputError("the model already has platen bodies: wrap a particles or packing file, "
                       "not a sample");

  if (opt.test != "uniaxial" && opt.test != "brazilian")
    throw InputError("--test '" + opt.test + "': use uniaxial or brazilian");

  Model m = in;
  m.info.stage = Stage::sample;
  const Extent e = measure(in);
  SampleInfo s = in.sample ? *in.sample : opt.test == "brazilian" ? measured_disc(in) : measured_cylinder(in, e);
  s.axis = {0, 0, 1};
  // Platen faces touch the outermost material points (contact at the point radius) without
  // overlap: an initial overlap would start the test with a force spike.
  double pmin = INFINITY, pmax = -INFINITY;
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    pmin = std::min(pmin, in.points.x[3 * i + 2] - in.points.radius[i]);
    pmax = std::max(pmax, in.points.x[3 * i + 2] + in.points.radius[i]);
  }
  s.platen_bottom = pmin;
  s.platen_top = pmax;
  s.platen_diameter = opt.platen_diameter > 0 ? opt.platen_diameter : 1.2 * s.diameter;

  // Rock–cement pairs that touch may be bonded (DESIGN §3.3); two rocks never are.
  s.bondable_pairs.clear();
  auto pairs = touching_bodies(in.points);
  for (std::size_t k = 0; k < pairs.size(); k += 2) {
    int ka = in.bodies.kind[pairs[k]], kb = in.bodies.kind[pairs[k + 1]];
    if ((ka == 0 && kb == 1) || (ka == 1 && kb == 0))
      s.bondable_pairs.insert(s.bondable_pairs.end(), {pairs[k], pairs[k + 1]});
  }

  if (opt.platen_mode == "rigid") {
    s.platen_mode = "rigid";
    s.platen_bodies = {-1, -1};
  } else {
    s.platen_mode = "body";
    const double h = opt.spacing > 0 ? opt.spacing : median_spacing(in.points);
    const double T = std::max(1, static_cast<int>(std::lround(opt.platen_thickness / h))) * h;
    const double R = 0.5 * s.platen_diameter;
    Material pm = opt.platen;
    pm.horizon = 0;
    for (const auto& mat : in.materials) pm.horizon = std::max(pm.horizon, mat.horizon);
    const int mat = m.add_material(pm);
    const char* names[2] = {"platen-bottom", "platen-top"};
    const double z0[2] = {pmin - T, pmax};
    for (int k = 0; k < 2; ++k) {
      const int b = static_cast<int>(m.bodies.size());
      m.bodies.kind.push_back(static_cast<int>(BodyKind::platen));
      m.bodies.material.push_back(mat);
      m.bodies.name.push_back(names[k]);
      m.bodies.surface.push_back(geom::cylinder_mesh({e.cx, e.cy, z0[k]}, R, T));
      m.bodies.volume_correction.push_back(1.0);
      const double gx = std::isnan(opt.grid_origin[0]) ? e.cx : opt.grid_origin[0];
      const double gy = std::isnan(opt.grid_origin[1]) ? e.cy : opt.grid_origin[1];
      m.points.append(disc_points(e.cx, e.cy, R, z0[k], T, h, 0, gx, gy), b);
      s.platen_bodies[k] = b;
    }
  }
  if (m.packing) {
    // The platens were not packed: identity transforms, no contact force.
    auto& pk = *m.packing;
    while (pk.rotation.size() < 4 * m.bodies.size()) pk.rotation.insert(pk.rotation.end(), {1.0, 0.0, 0.0, 0.0});
    pk.translation.resize(3 * m.bodies.size(), 0.0);
    pk.contact_force.resize(3 * m.points.size(), 0.0);
  }
  m.sample = s;
  return m;
}

}  // namespace pd
