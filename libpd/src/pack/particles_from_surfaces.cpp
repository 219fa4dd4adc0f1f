#include "pd/particles_from_surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <random>
#include <sstream>

#include "geom/error.hpp"
#include "geom/lattice_points.hpp"
#include "geom/read_surface.hpp"
#include "geom/tetrahedralise.hpp"
#include "geom/validate_surface.hpp"

namespace pd {

namespace {

using geom::InputError;

constexpr double kTetCellPerSpacing = 2.0;

void check_options(const ParticleOptions& o) {
  if (o.method != "tet" && o.method != "lattice")
    throw InputError("--method '" + o.method + "': use tet or lattice");
  if (!(o.spacing > 0) || !std::isfinite(o.spacing))
    throw InputError("--spacing must be a positive length in metres, got " + std::to_string(o.spacing));
  if (!(o.unit > 0)) throw InputError("--unit must give a positive scale");
  if (o.repeat < 1) throw InputError("--repeat must be at least 1");
  if (!(o.scale_min > 0) || !(o.scale_max >= o.scale_min))
    throw InputError("--scale-range MIN:MAX needs 0 < MIN ≤ MAX");
  if (!(o.facet_distance_ratio > 0)) throw InputError("facet distance ratio must be positive");
}

// The largest side of the surface's bounding box [m].
double largest_extent(const geom::Mesh& mesh) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t i = 0; i + 2 < mesh.V.size(); i += 3)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], mesh.V[i + d]), hi[d] = std::max(hi[d], mesh.V[i + d]);
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.0});
}

struct Sampled {
  geom::Mesh mesh;
  geom::PointSample points;
  SurfaceSummary summary;
};

Sampled sample_one(const std::string& file, const ParticleOptions& opt) {
  Sampled s;
  s.mesh = geom::read_surface(file, opt.unit);
  // A particle of a metre or more is a millimetre file read as metres (the tools' lengths stay
  // under 1 m: tools/common/cli.hpp, max_length).
  const double extent = largest_extent(s.mesh);
  if (extent >= 1.0) {
    std::ostringstream msg;
    msg << file << ": the surface is " << extent << " m across (its coordinates x " << opt.unit
        << " m), and pdcgm's particles are under 1 m: "
        << (opt.unit == 1.0 ? "is the file in millimetres? give --unit mm" : "check the file's unit");
    throw InputError(msg.str());
  }
  geom::SurfaceReport rep = geom::validate_surface(s.mesh, file);
  s.points = surface_points(s.mesh, opt);
  if (s.points.size() == 0)
    throw InputError(file + ": no material point falls inside the surface at spacing " +
                     std::to_string(opt.spacing) + " m — use a smaller --spacing");
  s.summary.file = file;
  s.summary.points = s.points.size();
  s.summary.volume = rep.volume;
  s.summary.volume_correction = s.points.volume_correction;
  s.summary.uncorrected_error = s.points.uncorrected_volume_error;
  s.summary.flipped = rep.flipped;
  std::vector<double> h(s.points.size());
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = std::cbrt(s.points.volume[i]);
  std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
  s.summary.median_spacing = h[h.size() / 2];
  return s;
}

}  // namespace

geom::PointSample surface_points(const geom::Mesh& mesh, const ParticleOptions& opt) {
  if (opt.method == "tet") {
    geom::TetOptions t;
    // --spacing is the point spacing V^(1/3) in both methods. Mesh_3's cell size bounds
    // circumradii, and its tetrahedra come out smaller: with the facet bounds below the
    // median V^(1/3) is ≈ 0.5 × cell size (measured on NIST particles, docs/mesh2points.md).
    t.spacing = kTetCellPerSpacing * opt.spacing;
    t.facet_distance_ratio = opt.facet_distance_ratio;
    t.feature_angle = opt.feature_angle;
    return geom::tet_points(mesh, t);
  }
  geom::LatticeOptions l;
  l.spacing = opt.spacing;
  l.origin = opt.lattice_origin;
  return geom::lattice_points(mesh, l);
}

namespace {

/// Uniform double in [0, 1) from a 64-bit draw (portable, unlike std::uniform_real_distribution).
double unit_draw(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

Model particles_from_surfaces(const std::vector<std::string>& files, const ParticleOptions& opt,
                              std::vector<SurfaceSummary>* summary) {
  check_options(opt);
  if (files.empty()) throw InputError("no surface files given");
  std::vector<Sampled> sampled(files.size());
  std::vector<std::exception_ptr> errors(files.size());
  std::size_t done = 0;
  // Surfaces are independent; tet_points is deterministic in any thread (geom contract).
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < files.size(); ++k) {
    try {
      sampled[k] = sample_one(files[k], opt);
    } catch (...) {
      errors[k] = std::current_exception();
      continue;
    }
    // Only surfaces that succeeded count: a run that fails never reports 100 %.
#pragma omp critical(pdcgm_progress)
    {
      ++done;
      if (opt.progress) opt.progress(done, files.size());
    }
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);

  Model m;
  m.info.stage = Stage::particles;
  const int mat = m.add_material(opt.material);
  std::mt19937_64 rng(opt.seed);
  for (std::size_t k = 0; k < files.size(); ++k) {
    const Sampled& s = sampled[k];
    const std::string stem = std::filesystem::path(files[k]).stem().string();
    // Volume-weighted centroid of the points: the centre about which copies are scaled.
    double c[3] = {0, 0, 0}, vol = 0;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      for (int d = 0; d < 3; ++d) c[d] += s.points.volume[i] * s.points.x[3 * i + d];
      vol += s.points.volume[i];
    }
    for (double& v : c) v /= vol;
    for (int r = 0; r < opt.repeat; ++r) {
      const double f = opt.scale_min + (opt.scale_max - opt.scale_min) * unit_draw(rng);
      const int body = static_cast<int>(m.bodies.size());
      Points p;
      p.x.resize(s.points.x.size());
      for (std::size_t i = 0; i < s.points.size(); ++i)
        for (int d = 0; d < 3; ++d) p.x[3 * i + d] = c[d] + f * (s.points.x[3 * i + d] - c[d]);
      p.volume = s.points.volume;
      for (double& v : p.volume) v *= f * f * f;
      p.radius = s.points.radius;
      for (double& v : p.radius) v *= f;
      p.body.assign(s.points.size(), 0);
      p.surface = s.points.surface;
      p.normal = s.points.normal;
      m.points.append(p, body);
      geom::Mesh mesh = s.mesh;
      for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
        for (int d = 0; d < 3; ++d) mesh.V[3 * v + d] = c[d] + f * (mesh.V[3 * v + d] - c[d]);
      m.bodies.kind.push_back(static_cast<int>(opt.kind));
      m.bodies.material.push_back(mat);
      m.bodies.name.push_back(opt.repeat > 1 ? stem + "#" + std::to_string(r) : stem);
      m.bodies.surface.push_back(std::move(mesh));
      m.bodies.volume_correction.push_back(s.points.volume_correction);
    }
    if (summary) summary->push_back(s.summary);
  }
  return m;
}

}  // namespace pd
