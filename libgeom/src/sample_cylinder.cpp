#include "geom/sample_cylinder.hpp"

#include <cmath>
#include <numbers>

#include "geom/cylinder_mesh.hpp"
#include "geom/error.hpp"

namespace geom {

double SampleCylinder::polygon_radius() const {
  const double a = 2 * std::numbers::pi / segments;
  return radius * std::sqrt(a / std::sin(a));
}

double SampleCylinder::volume() const { return std::numbers::pi * radius * radius * height; }

Mesh SampleCylinder::mesh() const {
  if (segments < 8) throw InputError("sample cylinder: use at least 8 segments");
  Mesh m = cylinder_mesh({0, 0, z0}, polygon_radius(), height, segments);
  const double c = std::cos(phase), s = std::sin(phase);
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    const double x = m.V[3 * v], y = m.V[3 * v + 1];
    m.V[3 * v] = cx + c * x - s * y;
    m.V[3 * v + 1] = cy + s * x + c * y;
  }
  return m;
}

bool SampleCylinder::contains(const double p[3]) const {
  if (!(p[2] > z0 && p[2] < z0 + height)) return false;
  const double x = p[0] - cx, y = p[1] - cy;
  const double a = 2 * std::numbers::pi / segments;
  // The side between vertices k and k + 1 (angles phase + k a, phase + (k + 1) a) has its
  // outward normal at phase + (k + ½) a and lies at polygon_radius · cos(a/2) from the axis.
  double th = std::atan2(y, x) - phase;
  th -= 2 * std::numbers::pi * std::floor(th / (2 * std::numbers::pi));
  const int k = static_cast<int>(th / a) % segments;
  const double phi = phase + (k + 0.5) * a;
  return x * std::cos(phi) + y * std::sin(phi) < polygon_radius() * std::cos(0.5 * a);
}

}  // namespace geom
