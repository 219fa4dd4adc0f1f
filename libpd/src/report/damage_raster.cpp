#include "pd/damage_raster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "geom/error.hpp"

namespace pd {
namespace {

using Vec3 = std::array<double, 3>;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// The picture's axes: e₁ across (the world axis least aligned with the loading axis, made
/// perpendicular to it: x̂ for the z axis), e₂ = axis × e₁ the viewing direction, and the axis.
struct SampleFrame {
  Vec3 e1, e2, axis;
};

SampleFrame frame_of(const SampleInfo& s) {
  SampleFrame f;
  const double length = std::sqrt(dot(s.axis, s.axis));
  for (std::size_t k = 0; k < 3; ++k) f.axis[k] = s.axis[k] / length;
  std::size_t least = 0;
  for (std::size_t k = 1; k < 3; ++k)
    if (std::abs(f.axis[k]) < std::abs(f.axis[least])) least = k;
  // A Brazilian disc (axis x, loaded along z) is seen along its own axis: e₁ = ŷ across its
  // face, so that the crack along the loaded diameter shows as a line.
  if (s.test == "brazilian") least = 1;
  // e₁ = (ê − (ê·n) n) / |…| for that world axis ê; |…|² = 1 − (ê·n)².
  const double along = f.axis[least], norm = std::sqrt(1 - along * along);
  for (std::size_t k = 0; k < 3; ++k) f.e1[k] = ((k == least ? 1.0 : 0.0) - along * f.axis[k]) / norm;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t i = (k + 1) % 3, j = (k + 2) % 3;
    f.e2[k] = f.axis[i] * f.e1[j] - f.axis[j] * f.e1[i];
  }
  return f;
}

}  // namespace

DamageRaster render_damage(const std::vector<double>& x, const std::vector<double>& damage,
                           const SampleInfo& sample, const DamageRasterOptions& opt) {
  if (x.size() != 3 * damage.size())
    throw geom::InputError("damage picture: " + std::to_string(x.size()) + " coordinates for " +
                           std::to_string(damage.size()) + " damage values; give 3 per point");
  const double h = opt.spacing;
  if (!(h > 0) || !std::isfinite(h))
    throw geom::InputError("damage picture: point spacing " + std::to_string(h) + " m; give h > 0");
  if (!(sample.diameter > 0) || !(sample.height > 0) || !(dot(sample.axis, sample.axis) > 0))
    throw geom::InputError("damage picture: the sample has no cylinder (diameter " +
                           std::to_string(sample.diameter) + " m, height " + std::to_string(sample.height) +
                           " m); only samples made by cement have one");
  const double pixel = opt.pixel > 0 ? opt.pixel : h / 6;
  const double slab = opt.slab > 0 ? opt.slab : h;
  const double margin = std::max(h, 0.1 * sample.diameter);

  DamageRaster r;
  r.pixel = pixel;
  r.left = -0.5 * sample.diameter - margin;
  r.bottom = -margin;
  const double across = sample.diameter + 2 * margin, along = sample.height + 2 * margin;
  if (across / pixel > 4000 || along / pixel > 4000)
    throw geom::InputError("damage picture: " + std::to_string(int(across / pixel)) + " × " +
                           std::to_string(int(along / pixel)) + " pixels of " + std::to_string(pixel) +
                           " m; choose a larger pixel");
  r.width = std::max(1, int(std::ceil(across / pixel)));
  r.height = std::max(1, int(std::ceil(along / pixel)));
  r.damage.assign(std::size_t(r.width) * std::size_t(r.height), std::numeric_limits<float>::quiet_NaN());

  const SampleFrame f = frame_of(sample);
  const Vec3 c = sample.center;
  // Each point covers the square of side h centred on it: the squares of a lattice's points
  // tile the picture without gaps (discs of diameter h would leave a hole at every corner
  // of the lattice's cells) and without reaching past their neighbours' centres. A square
  // narrower than a pixel still covers the pixel it falls in.
  const double half = 0.5 * h;
  const int reach = int(std::ceil(half / pixel));
  for (std::size_t i = 0; i < damage.size(); ++i) {
    const Vec3 d{x[3 * i] - c[0], x[3 * i + 1] - c[1], x[3 * i + 2] - c[2]};
    if (opt.view == DamageView::section && std::abs(dot(d, f.e2)) > slab) continue;
    const double a = dot(d, f.e1), z = dot(d, f.axis) + 0.5 * sample.height;
    const double u = (a - r.left) / pixel, v = (z - r.bottom) / pixel;  // in pixels
    const int ci = int(std::floor(u)), ri = int(std::floor(v));
    const float phi = float(damage[i]);
    for (int row = ri - reach; row <= ri + reach; ++row) {
      if (row < 0 || row >= r.height) continue;
      for (int col = ci - reach; col <= ci + reach; ++col) {
        if (col < 0 || col >= r.width) continue;
        const double du = (col + 0.5 - u) * pixel, dv = (row + 0.5 - v) * pixel;
        if ((std::abs(du) > half || std::abs(dv) > half) && !(col == ci && row == ri)) continue;
        float& cell = r.damage[std::size_t(row) * std::size_t(r.width) + std::size_t(col)];
        // The largest φ over the pixel, whatever the points' order.
        if (std::isnan(cell) || phi > cell) cell = phi;
      }
    }
  }
  return r;
}

}  // namespace pd
