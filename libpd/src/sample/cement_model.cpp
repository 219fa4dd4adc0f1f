// The last step of cement_sample (cement_steps.hpp; docs/cement.md): the sample model, its
// rocks, then its cement, then (wrap_sample) the platens, with the sample's description and
// the rock–cement pairs that may bond.
#include <algorithm>
#include <cmath>
#include <utility>

#include "cement_steps.hpp"
#include "geom/enclosed_volume.hpp"
#include "pd/thin_close_points.hpp"
#include "pd/wrap_sample.hpp"

namespace pd::cement_detail {

namespace {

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

// The sample's bodies before the platens: rocks, then cement.
struct SampleBodies {
  Model model;                   // stage sample, no SampleInfo yet
  std::vector<int> rock_body;    // #rocks model body of each rock (-1: unresolved, dropped)
  std::vector<int> cement_body;  // #solids model body of each cement solid (-1: dropped)
  double rock_total = 0;         // Σ enclosed volume of the rock bodies [m³]
  double cement_total = 0;       // Σ volume of the cement bodies kept [m³]
};

SampleBodies sample_bodies(const Model& in, const std::vector<RockBody>& rocks, const geom::CementGeometry& g,
                           const std::vector<geom::PointSample>& cement_points, const geom::SampleCylinder& cyl,
                           const CementSampleOptions& opt, double grid_top, CementSummary& sum) {
  const std::size_t B = in.bodies.size();
  SampleBodies out;
  Model& m = out.model;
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
  double& rock_total = out.rock_total;
  // A whole rock's lattice is its own: its points may reach past the sample grid's end
  // layers, where the platens would seat on them alone (discretise_rocks).
  const bool clip_whole = opt.truncate && (opt.rock_method == "lattice" || opt.cement_method == "lattice");
  const double z_bottom = cyl.z0 - 1e-9 * opt.spacing;
  for (const auto& r : rocks) {
    if (r.unresolved) {
      out.rock_body.push_back(-1);
      continue;
    }
    out.rock_body.push_back(static_cast<int>(m.bodies.size()));
    rock_total += geom::enclosed_volume(r.surface);
    if (!repointed(r, opt)) {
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
  std::vector<int>& cement_body = out.cement_body;
  cement_body.assign(g.solids.size(), -1);
  double& cement_total = out.cement_total;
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
  return out;
}

// A Brazilian disc made in the working frame (to_disc_frame), turned back into the packing's:
// its axis along x, loaded along z; /sample says so, with D, t and H₀ = D, and the platens'
// lattice lies on the disc's grid there (a cube face on the disc's face and on its centre).
void turn_disc_back(Model& m, const geom::SampleCylinder& cyl, WrapOptions& wrap) {
  from_disc_frame(m);
  SampleInfo& s = *m.sample;
  s.test = "brazilian";
  s.thickness = cyl.height;
  s.height = s.diameter;
  s.center = {cyl.z0 + 0.5 * cyl.height, cyl.cx, cyl.cy};
  if (!std::isnan(wrap.grid_origin[0])) wrap.grid_origin = {cyl.z0, cyl.cx};
}

}  // namespace

Model sample_model(const Model& in, const std::vector<RockBody>& rocks, const geom::CementGeometry& g,
                   const std::vector<geom::PointSample>& cement_points, const geom::CementOptions& co,
                   const geom::SampleCylinder& cyl, const CementSampleOptions& opt, double grid_top,
                   CementSummary& sum) {
  SampleBodies bodies = sample_bodies(in, rocks, g, cement_points, cyl, opt, grid_top, sum);
  Model& m = bodies.model;
  const std::vector<int>& cement_body = bodies.cement_body;
  const double rock_total = bodies.rock_total, cement_total = bodies.cement_total;
  // Rocks of the packing that touch (and cement bodies that touch each other) have points as
  // close as the cement's were to the rocks: the same gap for them (thin_close_points.hpp).
  if (opt.min_point_distance > 0) sum.points_thinned = thin_close_points(m, opt.min_point_distance * opt.spacing);
  if (m.packing) m.packing->contact_force.assign(3 * m.points.size(), 0.0);
  const auto rock_bodies = std::count_if(bodies.rock_body.begin(), bodies.rock_body.end(), [](int b) { return b >= 0; });
  sum.cement_bodies = static_cast<int>(m.bodies.size()) - static_cast<int>(rock_bodies);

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
  if (opt.rock_method == "lattice" || opt.cement_method == "lattice") {
    wrap.grid_origin = {cyl.cx, cyl.cy};
    if (wrap.spacing <= 0) wrap.spacing = opt.spacing;
  }
  if (opt.test == "brazilian") turn_disc_back(m, cyl, wrap);
  m = wrap_sample(m, wrap);
  // Bondable pairs: rock–cement bodies whose surfaces meet (the Booleans' interfaces), which
  // point proximity (wrap_sample's estimate) can miss where tet points lie deep.
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t c = 0; c < g.solids.size(); ++c)
    if (cement_body[c] >= 0)
      for (int k = g.touch_offset[c]; k < g.touch_offset[c + 1]; ++k)
        if (const int rock = bodies.rock_body[g.touch_rock[k]]; rock >= 0) pairs.emplace_back(rock, cement_body[c]);
  std::sort(pairs.begin(), pairs.end());
  m.sample->bondable_pairs.clear();
  for (auto [a, b] : pairs) m.sample->bondable_pairs.insert(m.sample->bondable_pairs.end(), {a, b});
  return std::move(m);
}

}  // namespace pd::cement_detail
