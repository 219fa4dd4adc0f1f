#include "pd/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "geom/error.hpp"

namespace pd {

const char* to_string(Stage s) {
  switch (s) {
    case Stage::particles: return "particles";
    case Stage::packing: return "packing";
    case Stage::sample: return "sample";
    case Stage::result: return "result";
  }
  return "?";
}

Stage stage_from_string(const std::string& s) {
  for (Stage st : {Stage::particles, Stage::packing, Stage::sample, Stage::result})
    if (s == to_string(st)) return st;
  throw geom::InputError("unknown stage '" + s +
                         "' (expected particles, packing, sample or result)");
}

Material default_material(const std::string& name) {
  Material m;  // granite, paper Table 1 / Table 3
  m.name = name;
  if (name == "rock") return m;
  if (name == "cement") {
    // Paper Table 3 (Table 2's density "2.3" is a typo for 2300, DESIGN.md §4).
    m.density = 2300.0;
    m.youngs_modulus = 20e9;
    m.critical_stretch = 1e-4;
    return m;
  }
  if (name == "platen") {
    // "Elastic materials much stiffer than both the rock particles and the cement" (paper
    // §5.1): 10× rock E, steel-like density, never breaks.
    m.density = 7850.0;
    m.youngs_modulus = 550e9;
    m.critical_stretch = 0.0;
    return m;
  }
  throw geom::InputError("unknown material '" + name +
                         "': use rock, cement or platen, or give the properties explicitly");
}

void check_material(const Material& m, const std::string& what) {
  const std::string who = what + ": material '" + m.name + "'";
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  if (!(m.density > 0) || !std::isfinite(m.density))
    throw geom::InputError(who + ": density " + num(m.density) +
                           " kg/m³ must be positive and finite (cement: 2300)");
  if (!(m.youngs_modulus > 0) || !std::isfinite(m.youngs_modulus))
    throw geom::InputError(who + ": Young's modulus " + num(m.youngs_modulus) +
                           " Pa must be positive and finite (cement: 20e9)");
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    throw geom::InputError(who + ": Poisson's ratio " + num(m.poisson_ratio) +
                           " is outside (−1, 0.5); the LPS bulk modulus E/(3(1−2ν)) must be "
                           "positive and finite: use e.g. 0.2");
  if (!(m.critical_stretch >= 0) || !std::isfinite(m.critical_stretch))
    throw geom::InputError(who + ": critical stretch " + num(m.critical_stretch) +
                           " must be ≥ 0 and finite (0 = unbreakable)");
  if (!(m.horizon > 0) || !std::isfinite(m.horizon))
    throw geom::InputError(who + ": horizon " + num(m.horizon) +
                           " m must be positive and finite (the paper: 0.01)");
}

void Points::append(const Points& o, int body_offset) {
  x.insert(x.end(), o.x.begin(), o.x.end());
  volume.insert(volume.end(), o.volume.begin(), o.volume.end());
  radius.insert(radius.end(), o.radius.begin(), o.radius.end());
  for (int b : o.body) body.push_back(b + body_offset);
  surface.insert(surface.end(), o.surface.begin(), o.surface.end());
  normal.insert(normal.end(), o.normal.begin(), o.normal.end());
}

int Model::find_material(const std::string& name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return static_cast<int>(i);
  return -1;
}

int Model::add_material(const Material& m) {
  int i = find_material(m.name);
  if (i < 0) {
    materials.push_back(m);
    return static_cast<int>(materials.size() - 1);
  }
  const Material& o = materials[i];
  if (o.density != m.density || o.youngs_modulus != m.youngs_modulus ||
      o.poisson_ratio != m.poisson_ratio || o.critical_stretch != m.critical_stretch ||
      o.horizon != m.horizon)
    throw geom::InputError("two different materials are both named '" + m.name +
                           "': give them distinct names");
  return i;
}

namespace {

void require(bool ok, const std::string& what, const std::string& msg) {
  if (!ok) throw geom::InputError(what + ": " + msg);
}

std::string sz(std::size_t n) { return std::to_string(n); }

}  // namespace

void Model::check(const std::string& what) const {
  const std::size_t N = points.size();
  const std::size_t B = bodies.size();
  const auto& p = points;
  require(p.x.size() == 3 * N, what, "/points/x has " + sz(p.x.size() / 3) + " rows, /points/volume " + sz(N));
  require(p.radius.size() == N, what, "/points/radius has " + sz(p.radius.size()) + " entries, expected " + sz(N));
  require(p.body.size() == N, what, "/points/body has " + sz(p.body.size()) + " entries, expected " + sz(N));
  require(p.surface.size() == N, what, "/points/surface has " + sz(p.surface.size()) + " entries, expected " + sz(N));
  require(p.normal.size() == 3 * N, what, "/points/normal has " + sz(p.normal.size() / 3) + " rows, expected " + sz(N));
  require(bodies.material.size() == B && bodies.name.size() == B && bodies.surface.size() == B &&
              bodies.volume_correction.size() == B,
          what, "/bodies arrays differ in length (kind has " + sz(B) + ")");
  for (std::size_t i = 0; i < N; ++i) {
    if (p.body[i] < 0 || static_cast<std::size_t>(p.body[i]) >= B)
      require(false, what, "point " + sz(i) + " belongs to body " + std::to_string(p.body[i]) +
                               " but there are " + sz(B) + " bodies");
    if (!(p.volume[i] > 0) || !std::isfinite(p.volume[i]))
      require(false, what, "point " + sz(i) + " has a non-positive or non-finite volume");
  }
  for (const auto& mat : materials) check_material(mat, what);
  for (std::size_t b = 0; b < B; ++b) {
    if (bodies.material[b] < 0 || static_cast<std::size_t>(bodies.material[b]) >= materials.size())
      require(false, what, "body " + sz(b) + " refers to material " +
                               std::to_string(bodies.material[b]) + " but there are " +
                               sz(materials.size()) + " materials");
    if (bodies.kind[b] < 0 || bodies.kind[b] > 2)
      require(false, what, "body " + sz(b) + " has kind " + std::to_string(bodies.kind[b]) +
                               " (expected 0 rock, 1 cement, 2 platen)");
    const auto& s = bodies.surface[b];
    require(s.V.size() % 3 == 0 && s.F.size() % 3 == 0, what,
            "surface of body " + sz(b) + " is not #V×3 / #F×3");
    for (int v : s.F)
      if (v < 0 || static_cast<std::size_t>(v) >= s.num_vertices())
        require(false, what, "surface of body " + sz(b) + " has a face index out of range");
  }
  if (packing) {
    require(packing->rotation.size() == 4 * B && packing->translation.size() == 3 * B, what,
            "/packing transforms are not one per body");
    require(packing->contact_force.empty() || packing->contact_force.size() == 3 * N, what,
            "/packing/contact_force is not #N×3");
  }
  if (sample) {
    const auto& s = *sample;
    require(s.bondable_pairs.size() % 2 == 0, what, "/sample/bondable_pairs is not #P×2");
    for (int b : s.bondable_pairs)
      require(b >= 0 && static_cast<std::size_t>(b) < B, what,
              "/sample/bondable_pairs names body " + std::to_string(b) + " of " + sz(B));
    if (s.platen_mode == "body") {
      for (int b : s.platen_bodies)
        require(b >= 0 && static_cast<std::size_t>(b) < B &&
                    bodies.kind[b] == static_cast<int>(BodyKind::platen),
                what, "/sample platen_bodies must name two bodies of kind platen");
    } else {
      require(s.platen_mode == "rigid" || s.platen_mode == "none", what,
              "/sample platen_mode '" + s.platen_mode + "' (expected rigid, body or none)");
    }
  }
}

double sample_point_spacing(const Model& model) {
  std::vector<double> spacing;
  for (std::size_t i = 0; i < model.points.size(); ++i)
    if (model.bodies.kind[std::size_t(model.points.body[i])] != static_cast<int>(BodyKind::platen))
      spacing.push_back(std::cbrt(model.points.volume[i]));
  if (spacing.empty()) return std::numeric_limits<double>::quiet_NaN();
  auto mid = spacing.begin() + static_cast<std::ptrdiff_t>(spacing.size() / 2);
  std::nth_element(spacing.begin(), mid, spacing.end());
  return *mid;
}

double loaded_area(const SampleInfo& s) {
  if (s.test == "brazilian") return 0.5 * std::numbers::pi * s.diameter * s.thickness;
  return 0.25 * std::numbers::pi * s.diameter * s.diameter;
}

}  // namespace pd
