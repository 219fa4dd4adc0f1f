#include "geom/rockgen.hpp"

#include <cmath>
#include <exception>
#include <numbers>
#include <sstream>
#include <string>

#include "geom/error.hpp"
#include "geom/icosphere.hpp"
#include "geom/shape_measures.hpp"
#include "geom/splitmix64.hpp"
#include "geom/spherical_harmonics.hpp"
#include "rockgen_random.hpp"

namespace geom {

namespace {

using detail::uniform01;


bool inside(double v, const std::array<double, 2>& range) { return v >= range[0] && v <= range[1]; }

// Uniformly random rotation matrix (row-major) from a uniform unit quaternion (Shoemake 1992,
// Graphics Gems III: q = (sqrt(1−u1) sin 2πu2, sqrt(1−u1) cos 2πu2, sqrt(u1) sin 2πu3, sqrt(u1) cos 2πu3)).
std::array<double, 9> random_rotation(std::mt19937_64& rng) {
  const double u1 = uniform01(rng), u2 = uniform01(rng), u3 = uniform01(rng);
  const double t = 2.0 * std::numbers::pi;
  const double w = std::sqrt(1 - u1) * std::sin(t * u2), x = std::sqrt(1 - u1) * std::cos(t * u2);
  const double y = std::sqrt(u1) * std::sin(t * u3), z = std::sqrt(u1) * std::cos(t * u3);
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

struct Rock {
  Mesh mesh;
  int attempts = 0;
  std::array<double, 3> star_centre{};
};

Rock make_rock(const RockgenOptions& opt, const Mesh& sphere, int index) {
  std::mt19937_64 rng(splitmix64(splitmix64(opt.seed) + static_cast<std::uint64_t>(index)));
  const double esd = opt.esd_min + uniform01(rng) * (opt.esd_max - opt.esd_min);
  const RockShapeModel& model = opt.model;
  const std::size_t nv = sphere.num_vertices();
  Rock rock;
  for (int attempt = 1; attempt <= opt.max_attempts; ++attempt) {
    const RockShape shape = draw_rock_shape(model, rng);
    Mesh mesh = sphere;
    bool ok = true;
    for (std::size_t i = 0; i < nv && ok; ++i) {
      // R̄ = 1: the threshold is a fraction of the mean radius.
      const double r = shape.radius(&sphere.V[3 * i]);
      if (!(r >= model.r_min_fraction && r > 0.0)) ok = false;
      for (int d = 0; d < 3; ++d) mesh.V[3 * i + d] *= r;
    }
    if (!ok) continue;
    const ShapeMeasures m = shape_measures(mesh);
    if (!inside(m.l_over_t, model.l_over_t) || !inside(m.w_over_t, model.w_over_t) ||
        !inside(m.w_over_l, model.w_over_l) || !inside(m.t_over_w, model.t_over_w) ||
        !inside(m.b_over_a, model.b_over_a) || !inside(m.c_over_b, model.c_over_b))
      continue;
    // x' = s R (x − centroid): centroid to the origin, random orientation, ESD to the target.
    const auto R = random_rotation(rng);
    const double s = esd / m.esd;
    for (std::size_t i = 0; i < nv; ++i) {
      const double p[3] = {mesh.V[3 * i] - m.centroid[0], mesh.V[3 * i + 1] - m.centroid[1],
                           mesh.V[3 * i + 2] - m.centroid[2]};
      for (int d = 0; d < 3; ++d)
        mesh.V[3 * i + d] = s * (R[3 * d] * p[0] + R[3 * d + 1] * p[1] + R[3 * d + 2] * p[2]);
    }
    // The ellipsoid's centre, about which the surface is star-shaped, maps to s R (0 − centroid).
    for (int d = 0; d < 3; ++d)
      rock.star_centre[d] =
          -s * (R[3 * d] * m.centroid[0] + R[3 * d + 1] * m.centroid[1] + R[3 * d + 2] * m.centroid[2]);
    rock.mesh = std::move(mesh);
    rock.attempts = attempt;
    return rock;
  }
  throw InputError("rock " + std::to_string(index + 1) + " had no acceptable shape in " +
                   std::to_string(opt.max_attempts) +
                   " draws; the model's acceptance ranges do not match its statistics (widen them)");
}

}  // namespace

std::vector<Mesh> generate_rocks(const RockgenOptions& opt, RockgenStats* stats) {
  if (opt.count < 1)
    throw InputError("number of rocks " + std::to_string(opt.count) + " must be at least 1");
  if (!(opt.esd_min > 0.0) || !std::isfinite(opt.esd_max) || !std::isfinite(opt.esd_min)) {
    std::ostringstream msg;
    msg << "rock size range " << opt.esd_min << ":" << opt.esd_max
        << " must hold positive, finite diameters [m], e.g. 0.014:0.020";
    throw InputError(msg.str());
  }
  if (opt.esd_max < opt.esd_min) {
    std::ostringstream msg;
    msg << "rock size range " << opt.esd_min << ":" << opt.esd_max
        << " has min > max; give it as MIN:MAX, e.g. 0.014:0.020";
    throw InputError(msg.str());
  }
  if (opt.max_attempts < 1)
    throw InputError("max_attempts " + std::to_string(opt.max_attempts) + " must be at least 1");
  const Mesh sphere = icosphere(opt.level);  // throws for a bad level

  std::vector<Rock> rocks(opt.count);
  std::vector<std::string> errors(opt.count);
  // Each iteration writes only rocks[i] / errors[i]: the result does not depend on the threads.
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < opt.count; ++i) {
    try {
      rocks[i] = make_rock(opt, sphere, i);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  for (const auto& e : errors)
    if (!e.empty()) throw InputError(e);

  std::vector<Mesh> out;
  out.reserve(opt.count);
  if (stats) {
    stats->attempts.clear();
    stats->star_centre.clear();
  }
  for (auto& r : rocks) {
    if (stats) {
      stats->attempts.push_back(r.attempts);
      stats->star_centre.push_back(r.star_centre);
    }
    out.push_back(std::move(r.mesh));
  }
  return out;
}

}  // namespace geom
