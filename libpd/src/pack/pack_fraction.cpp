#include "pd/pack_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geom/error.hpp"
#include "geom/surface_query.hpp"

namespace pd {

FractionRegion central_region(double mould_diameter, double mean_size, const std::vector<double>& centroid_z) {
  FractionRegion r;
  if (centroid_z.empty()) return r;
  const auto [lo, hi] = std::minmax_element(centroid_z.begin(), centroid_z.end());
  r.radius = 0.5 * mould_diameter - mean_size;
  r.bottom = *lo + mean_size;
  r.top = *hi - mean_size;
  return r;
}

RockFraction rock_fraction(const std::vector<geom::Mesh>& surfaces, const FractionRegion& region, double spacing) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw geom::InputError("rock fraction: lattice spacing " + std::to_string(spacing) + " m must be positive");
  RockFraction out;
  out.fraction = std::numeric_limits<double>::quiet_NaN();
  if (region.empty()) return out;
  // Cell centres h (i + ½) of a grid through the origin, inside the region.
  const double h = spacing;
  const auto first = [&](double lo) { return static_cast<long long>(std::ceil(lo / h - 0.5)); };
  const auto last = [&](double hi) { return static_cast<long long>(std::floor(hi / h - 0.5)); };
  const long long i0 = first(-region.radius), i1 = last(region.radius);
  const long long k0 = first(region.bottom), k1 = last(region.top);
  const double n_est = static_cast<double>(i1 - i0 + 1) * static_cast<double>(i1 - i0 + 1) * static_cast<double>(k1 - k0 + 1);
  if (n_est > 2147483648.0)
    throw geom::InputError("rock fraction: spacing " + std::to_string(h) + " m gives more than 2^31 samples");
  if (k1 < k0 || i1 < i0) return out;
  const geom::SurfaceQuery query(surfaces);
  const double r2 = region.radius * region.radius;
  std::size_t samples = 0, inside = 0;
  // Integer counts: the sums do not depend on the thread count.
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : samples, inside)
  for (long long k = k0; k <= k1; ++k)
    for (long long j = i0; j <= i1; ++j)
      for (long long i = i0; i <= i1; ++i) {
        const double p[3] = {h * (i + 0.5), h * (j + 0.5), h * (k + 0.5)};
        if (p[0] * p[0] + p[1] * p[1] > r2) continue;
        ++samples;
        if (query.inside(p) >= 0) ++inside;
      }
  out.samples = samples;
  out.inside = inside;
  if (samples) out.fraction = static_cast<double>(inside) / static_cast<double>(samples);
  return out;
}

}  // namespace pd
