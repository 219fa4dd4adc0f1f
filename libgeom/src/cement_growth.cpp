// The void lattice and the growth factors of cement_geometry: a factor is read off the
// sorted gauges of the void points, so no Boolean runs while it is searched (DESIGN §1).
#include <algorithm>
#include <cmath>

#include "cement_internal.hpp"

namespace geom::cement {

VoidLattice void_lattice(const SurfaceQuery& rocks, const SampleCylinder& cyl, double h,
                         const std::array<double, 3>& offset) {
  const double R = cyl.polygon_radius();
  const double lo[3] = {cyl.cx - R + offset[0] * h, cyl.cy - R + offset[1] * h, cyl.z0 + offset[2] * h};
  const int n[3] = {static_cast<int>(std::ceil(2 * R / h)) + 1, static_cast<int>(std::ceil(2 * R / h)) + 1,
                    static_cast<int>(std::ceil(cyl.height / h)) + 1};
  std::vector<std::vector<double>> layer(n[2]);
  std::vector<std::size_t> in_sample(n[2], 0);
  // Layers are independent; each writes only its own vectors, joined in order below.
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const double p[3] = {lo[0] + i * h, lo[1] + j * h, lo[2] + k * h};
        if (!cyl.contains(p)) continue;
        ++in_sample[k];
        if (rocks.inside(p) < 0) layer[k].insert(layer[k].end(), p, p + 3);
      }
  VoidLattice out;
  for (int k = 0; k < n[2]; ++k) {
    out.x.insert(out.x.end(), layer[k].begin(), layer[k].end());
    out.in_sample += in_sample[k];
  }
  return out;
}

double factor_for(std::vector<double> tau, std::size_t need) {
  if (need == 0) return 0;
  const auto finite_end = std::partition(tau.begin(), tau.end(), [](double t) { return t < kInf; });
  const std::size_t finite = static_cast<std::size_t>(finite_end - tau.begin());
  if (finite < need) return kInf;
  std::nth_element(tau.begin(), tau.begin() + (need - 1), finite_end);
  const double below = tau[need - 1];
  if (finite == need) return std::nextafter(below, kInf);
  const double above = *std::min_element(tau.begin() + need, finite_end);
  return 0.5 * (below + above);
}

}  // namespace geom::cement
