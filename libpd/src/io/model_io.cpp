#include "model_io.hpp"

#include <ctime>

#include "geom/error.hpp"
#include "pd/atomic_output.hpp"
#include "pd/read_model.hpp"
#include "pd/write_model.hpp"

namespace pd::detail {

namespace {

using h5::attr;
using I64 = std::int64_t;

std::string now_iso() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&t));
  return buf;
}

void check_material_name(const std::string& n) {
  if (n.empty() || n.find_first_of("/.") != std::string::npos)
    throw geom::InputError("material name '" + n + "' is empty or holds '/' or '.': rename it");
}

void write_materials(hid_t f, const std::vector<Material>& mats) {
  h5::group(f, "/materials");
  for (std::size_t i = 0; i < mats.size(); ++i) {
    const Material& m = mats[i];
    check_material_name(m.name);
    std::string g = "/materials/" + m.name;
    h5::group(f, g);
    attr(f, g, "index", static_cast<I64>(i));
    attr(f, g, "density", m.density);
    attr(f, g, "youngs_modulus", m.youngs_modulus);
    attr(f, g, "poisson_ratio", m.poisson_ratio);
    attr(f, g, "critical_stretch", m.critical_stretch);
    attr(f, g, "horizon", m.horizon);
  }
}

std::vector<Material> read_materials(const h5::File& f) {
  auto names = h5::list(f, "/materials");
  std::vector<Material> mats(names.size());
  std::vector<bool> seen(names.size(), false);
  for (const auto& n : names) {
    std::string g = "/materials/" + n;
    I64 i = h5::attr_i8(f, g, "index");
    if (i < 0 || static_cast<std::size_t>(i) >= names.size() || seen[i])
      throw geom::InputError(f.path() + ": " + g + "@index is " + std::to_string(i) +
                             ", expected a distinct index below " + std::to_string(names.size()));
    seen[i] = true;
    Material& m = mats[i];
    m.name = n;
    m.density = h5::attr_f8(f, g, "density");
    m.youngs_modulus = h5::attr_f8(f, g, "youngs_modulus");
    m.poisson_ratio = h5::attr_f8(f, g, "poisson_ratio");
    m.critical_stretch = h5::attr_f8(f, g, "critical_stretch");
    m.horizon = h5::attr_f8(f, g, "horizon");
    // Files before 2026-12-24 also hold contact_radius, which nothing used: left unread.
  }
  return mats;
}

void write_packing(hid_t f, const PackingInfo& p, hsize_t B, hsize_t N) {
  const std::string g = "/packing";
  h5::group(f, g);
  h5::write(f, g + "/rotation", p.rotation, {B, 4});
  h5::write(f, g + "/translation", p.translation, {B, 3});
  if (!p.contact_force.empty()) h5::write(f, g + "/contact_force", p.contact_force, {N, 3});
  h5::write(f, g + "/history", p.history, {p.history.size() / 3, 3});
  attr(f, g, "model", p.model);
  attr(f, g, "body_force", p.body_force);
  attr(f, g, "body_force_magnitude", p.body_force_magnitude);
  attr(f, g, "mould_diameter", p.mould_diameter);
  attr(f, g, "mould_floor_z", p.mould_floor_z);
  attr(f, g, "friction", p.friction);
  attr(f, g, "rock_fraction", p.rock_fraction);
  attr(f, g, "coordination_number", p.coordination_number);
  attr(f, g, "seed", static_cast<I64>(p.seed));
}

PackingInfo read_packing(const h5::File& f, hsize_t B, hsize_t N) {
  const std::string g = "/packing";
  PackingInfo p;
  p.rotation = h5::read_f8(f, g + "/rotation", {B, 4});
  p.translation = h5::read_f8(f, g + "/translation", {B, 3});
  if (h5::exists(f.id(), g + "/contact_force"))
    p.contact_force = h5::read_f8(f, g + "/contact_force", {N, 3});
  p.history = h5::read_f8(f, g + "/history", {0, 3});
  p.model = h5::attr_str(f, g, "model");
  p.body_force = h5::attr_str(f, g, "body_force");
  p.body_force_magnitude = h5::attr_f8(f, g, "body_force_magnitude");
  p.mould_diameter = h5::attr_f8(f, g, "mould_diameter");
  p.mould_floor_z = h5::attr_f8(f, g, "mould_floor_z");
  p.friction = h5::attr_f8(f, g, "friction");
  p.rock_fraction = h5::attr_f8(f, g, "rock_fraction");
  p.coordination_number = h5::attr_f8(f, g, "coordination_number");
  p.seed = static_cast<std::uint64_t>(h5::attr_i8(f, g, "seed"));
  return p;
}

std::vector<double> arr(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

void write_sample(hid_t f, const SampleInfo& s) {
  const std::string g = "/sample";
  h5::group(f, g);
  h5::write(f, g + "/bondable_pairs", s.bondable_pairs, {s.bondable_pairs.size() / 2, 2});
  h5::write(f, g + "/platen_bodies", std::vector<int>{s.platen_bodies[0], s.platen_bodies[1]}, {2});
  attr(f, g, "scheme", s.scheme);
  attr(f, g, "target_cement_fraction", s.target_cement_fraction);
  attr(f, g, "cement_fraction", s.cement_fraction);
  attr(f, g, "rock_fraction", s.rock_fraction);
  attr(f, g, "void_fraction", s.void_fraction);
  attr(f, g, "axis", arr(s.axis));
  attr(f, g, "center", arr(s.center));
  attr(f, g, "diameter", s.diameter);
  attr(f, g, "height", s.height);
  attr(f, g, "seed", static_cast<I64>(s.seed));
  attr(f, g, "platen_mode", s.platen_mode);
  attr(f, g, "platen_bottom", s.platen_bottom);
  attr(f, g, "platen_top", s.platen_top);
  attr(f, g, "platen_diameter", s.platen_diameter);
  attr(f, g, "interface_critical_stretch", s.interface_critical_stretch);
  // Only a disc says so: a uniaxial sample's file stays as it was before the Brazilian test.
  if (s.test != "uniaxial") {
    attr(f, g, "test", s.test);
    attr(f, g, "thickness", s.thickness);
  }
}

SampleInfo read_sample(const h5::File& f) {
  const std::string g = "/sample";
  SampleInfo s;
  s.bondable_pairs = h5::read_i4(f, g + "/bondable_pairs", {0, 2});
  auto pb = h5::read_i4(f, g + "/platen_bodies", {2});
  s.platen_bodies = {pb[0], pb[1]};
  s.scheme = h5::attr_str(f, g, "scheme");
  s.target_cement_fraction = h5::attr_f8(f, g, "target_cement_fraction");
  s.cement_fraction = h5::attr_f8(f, g, "cement_fraction");
  s.rock_fraction = h5::attr_f8(f, g, "rock_fraction");
  s.void_fraction = h5::attr_f8(f, g, "void_fraction");
  auto ax = h5::attr_f8v(f, g, "axis", 3);
  auto c = h5::attr_f8v(f, g, "center", 3);
  s.axis = {ax[0], ax[1], ax[2]};
  s.center = {c[0], c[1], c[2]};
  s.diameter = h5::attr_f8(f, g, "diameter");
  s.height = h5::attr_f8(f, g, "height");
  s.seed = static_cast<std::uint64_t>(h5::attr_i8(f, g, "seed"));
  s.platen_mode = h5::attr_str(f, g, "platen_mode");
  s.platen_bottom = h5::attr_f8(f, g, "platen_bottom");
  s.platen_top = h5::attr_f8(f, g, "platen_top");
  s.platen_diameter = h5::attr_f8(f, g, "platen_diameter");
  // Samples written before the interface rule have none: the smaller of the two materials'.
  if (h5::has_attr(f, g, "interface_critical_stretch"))
    s.interface_critical_stretch = h5::attr_f8(f, g, "interface_critical_stretch");
  if (h5::has_attr(f, g, "test")) {
    s.test = h5::attr_str(f, g, "test");
    s.thickness = h5::attr_f8(f, g, "thickness");
  }
  return s;
}

}  // namespace

const char* producer_of(Stage s) {
  switch (s) {
    case Stage::particles: return "mesh2points";
    case Stage::packing: return "pack";
    case Stage::sample: return "cement";
    case Stage::result: return "pdsolve";
  }
  return "?";
}

void write_model_into(const h5::File& file, const Model& m) {
  m.check(file.path());
  const hid_t f = file.id();
  const hsize_t N = m.points.size();
  const hsize_t B = m.bodies.size();
  attr(f, "/", "schema", std::string("pdcgm"));
  attr(f, "/", "schema_version", static_cast<I64>(kSchemaVersion));
  attr(f, "/", "stage", std::string(to_string(m.info.stage)));
  attr(f, "/", "creator", m.info.creator);
  attr(f, "/", "created", m.info.created.empty() ? now_iso() : m.info.created);

  const auto& p = m.points;
  h5::write(f, "/points/x", p.x, {N, 3});
  h5::write(f, "/points/volume", p.volume, {N});
  h5::write(f, "/points/radius", p.radius, {N});
  h5::write(f, "/points/body", p.body, {N});
  h5::write(f, "/points/surface", p.surface, {N});
  h5::write(f, "/points/normal", p.normal, {N, 3});

  const auto& b = m.bodies;
  h5::write(f, "/bodies/kind", b.kind, {B});
  h5::write(f, "/bodies/material", b.material, {B});
  h5::write_strings(f, "/bodies/name", b.name);
  h5::write(f, "/bodies/volume_correction", b.volume_correction, {B});
  h5::group(f, "/bodies/surface");
  for (hsize_t i = 0; i < B; ++i) {
    const std::string g = "/bodies/surface/" + std::to_string(i);
    const auto& s = b.surface[i];
    h5::write(f, g + "/vertices", s.V, {s.num_vertices(), 3});
    h5::write(f, g + "/faces", s.F, {s.num_faces(), 3});
  }
  write_materials(f, m.materials);
  if (m.packing) write_packing(f, *m.packing, B, N);
  if (m.sample) write_sample(f, *m.sample);
}

Model read_model_from(const h5::File& f) {
  Model m;
  if (!h5::has_attr(f, "/", "schema"))
    throw geom::InputError(f.path() + ": not a pdcgm file (no 'schema' attribute at the root) — "
                           "pdcgm tools read files written by mesh2points, pack, cement, pdsolve");
  std::string schema = h5::attr_str(f, "/", "schema");
  if (schema != "pdcgm")
    throw geom::InputError(f.path() + ": schema is '" + schema + "', not 'pdcgm' — this file was "
                           "not written by a pdcgm tool");
  I64 version = h5::attr_i8(f, "/", "schema_version");
  if (version > kSchemaVersion)
    throw geom::InputError(f.path() + ": schema version " + std::to_string(version) +
                           " is newer than this pdcgm reads (" + std::to_string(kSchemaVersion) +
                           ") — update pdcgm");
  if (version < 1)
    throw geom::InputError(f.path() + ": invalid schema version " + std::to_string(version));
  m.info.schema_version = static_cast<int>(version);
  m.info.stage = stage_from_string(h5::attr_str(f, "/", "stage"));
  m.info.creator = h5::attr_str(f, "/", "creator");
  m.info.created = h5::attr_str(f, "/", "created");

  std::vector<hsize_t> d;
  auto& p = m.points;
  p.volume = h5::read_f8(f, "/points/volume", {0}, &d);
  const hsize_t N = d[0];
  p.x = h5::read_f8(f, "/points/x", {N, 3});
  p.radius = h5::read_f8(f, "/points/radius", {N});
  p.body = h5::read_i4(f, "/points/body", {N});
  p.surface = h5::read_u1(f, "/points/surface", {N});
  p.normal = h5::read_f8(f, "/points/normal", {N, 3});

  auto& b = m.bodies;
  b.kind = h5::read_i4(f, "/bodies/kind", {0}, &d);
  const hsize_t B = d[0];
  b.material = h5::read_i4(f, "/bodies/material", {B});
  b.name = h5::read_strings(f, "/bodies/name", B);
  b.volume_correction = h5::read_f8(f, "/bodies/volume_correction", {B});
  b.surface.resize(B);
  for (hsize_t i = 0; i < B; ++i) {
    const std::string g = "/bodies/surface/" + std::to_string(i);
    b.surface[i].V = h5::read_f8(f, g + "/vertices", {0, 3});
    b.surface[i].F = h5::read_i4(f, g + "/faces", {0, 3});
  }
  m.materials = read_materials(f);
  if (h5::exists(f.id(), "/packing")) m.packing = read_packing(f, B, N);
  if (h5::exists(f.id(), "/sample")) m.sample = read_sample(f);
  m.check(f.path());
  return m;
}

}  // namespace pd::detail

namespace pd {

void write_model(const std::string& path, const Model& m) {
  AtomicOutput out(path);
  {
    h5::File f = h5::File::create(out.temp_path());
    detail::write_model_into(f, m);
    f.close();
  }
  out.commit();
}

Model read_model(const std::string& path, const std::vector<Stage>& accepted,
                 const std::string& tool) {
  h5::File f = h5::File::open(path);
  Model m = detail::read_model_from(f);
  if (!accepted.empty()) {
    bool ok = false;
    for (Stage s : accepted) ok = ok || s == m.info.stage;
    if (!ok) {
      std::string want;
      for (std::size_t i = 0; i < accepted.size(); ++i)
        want += std::string(i ? " or '" : "'") + to_string(accepted[i]) + "'";
      throw geom::InputError(path + ": stage is '" + to_string(m.info.stage) + "', " +
                             (tool.empty() ? std::string("this tool") : tool) + " needs " + want +
                             " — run " + detail::producer_of(accepted.front()) + " first");
    }
  }
  return m;
}

}  // namespace pd
