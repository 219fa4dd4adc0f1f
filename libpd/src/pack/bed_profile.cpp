#include "pd/bed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geom/error.hpp"
#include "geom/surface_query.hpp"

namespace pd {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(std::size_t in, std::size_t n) { return n ? static_cast<double>(in) / static_cast<double>(n) : kNaN; }

// Median of the finite values (NaN when none).
double finite_median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

}  // namespace

std::vector<double> BedProfile::by_height(int nr_max) const {
  const int n = nr_max < 0 ? nr : std::min(nr_max, nr);
  std::vector<double> out(nz);
  for (int iz = 0; iz < nz; ++iz) {
    std::size_t s = 0, in = 0;
    for (int ir = 0; ir < n; ++ir) s += samples[ir * nz + iz], in += inside[ir * nz + iz];
    out[iz] = ratio(in, s);
  }
  return out;
}

std::vector<double> BedProfile::by_radius(int iz0, int iz1) const {
  std::vector<double> out(nr);
  for (int ir = 0; ir < nr; ++ir) {
    std::size_t s = 0, in = 0;
    for (int iz = std::max(iz0, 0); iz < std::min(iz1, nz); ++iz) s += samples[ir * nz + iz], in += inside[ir * nz + iz];
    out[ir] = ratio(in, s);
  }
  return out;
}

double BedProfile::fraction(int nr_max, int iz0, int iz1) const {
  const int n = nr_max < 0 ? nr : std::min(nr_max, nr);
  std::size_t s = 0, in = 0;
  for (int ir = 0; ir < n; ++ir)
    for (int iz = std::max(iz0, 0); iz < std::min(iz1, nz); ++iz) s += samples[ir * nz + iz], in += inside[ir * nz + iz];
  return ratio(in, s);
}

BedProfile bed_profile(const std::vector<geom::Mesh>& surfaces, const ProfileGrid& grid, double spacing) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw geom::InputError("bed profile: lattice spacing " + std::to_string(spacing) + " m must be positive");
  if (!(grid.dr > 0) || !(grid.dz > 0))
    throw geom::InputError("bed profile: bins dr " + std::to_string(grid.dr) + " m, dz " + std::to_string(grid.dz) +
                           " m must be positive");
  BedProfile out;
  out.grid = grid;
  if (!(grid.radius > 0) || !(grid.top > grid.bottom)) return out;
  out.nr = std::max(1, static_cast<int>(std::ceil(grid.radius / grid.dr - 1e-9)));
  out.nz = std::max(1, static_cast<int>(std::ceil((grid.top - grid.bottom) / grid.dz - 1e-9)));
  out.samples.assign(static_cast<std::size_t>(out.nr) * out.nz, 0);
  out.inside.assign(out.samples.size(), 0);
  const double h = spacing;
  const auto first = [&](double lo) { return static_cast<long long>(std::ceil(lo / h - 0.5)); };
  const auto last = [&](double hi) { return static_cast<long long>(std::floor(hi / h - 0.5)); };
  const long long i0 = first(grid.cx - grid.radius), i1 = last(grid.cx + grid.radius);
  const long long j0 = first(grid.cy - grid.radius), j1 = last(grid.cy + grid.radius);
  const long long k0 = first(grid.bottom), k1 = last(grid.top);
  if (k1 < k0 || i1 < i0 || j1 < j0) return out;
  const double n_est = double(i1 - i0 + 1) * double(j1 - j0 + 1) * double(k1 - k0 + 1);
  if (n_est > 2147483648.0)
    throw geom::InputError("bed profile: spacing " + std::to_string(h) + " m gives more than 2^31 samples");
  const geom::SurfaceQuery query(surfaces);
  const double r2 = grid.radius * grid.radius;
  // One slab of the lattice per iteration; each lattice layer falls in one height bin, so
  // threads write disjoint bins only when their layers share none: count per layer, add after.
  const long long layers = k1 - k0 + 1;
  const int nr = out.nr;
  std::vector<std::size_t> layer_samples(static_cast<std::size_t>(layers) * nr, 0), layer_inside(layer_samples.size(), 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (long long k = k0; k <= k1; ++k) {
    std::size_t* s = &layer_samples[static_cast<std::size_t>(k - k0) * nr];
    std::size_t* in = &layer_inside[static_cast<std::size_t>(k - k0) * nr];
    for (long long j = j0; j <= j1; ++j)
      for (long long i = i0; i <= i1; ++i) {
        const double p[3] = {h * (i + 0.5), h * (j + 0.5), h * (k + 0.5)};
        const double rr = (p[0] - grid.cx) * (p[0] - grid.cx) + (p[1] - grid.cy) * (p[1] - grid.cy);
        if (rr >= r2) continue;
        const int ir = std::min(nr - 1, static_cast<int>(std::sqrt(rr) / grid.dr));
        ++s[ir];
        if (query.inside(p) >= 0) ++in[ir];
      }
  }
  for (long long k = k0; k <= k1; ++k) {
    const double z = h * (k + 0.5);
    const int iz = std::clamp(static_cast<int>((z - grid.bottom) / grid.dz), 0, out.nz - 1);
    for (int ir = 0; ir < nr; ++ir) {
      out.samples[ir * out.nz + iz] += layer_samples[static_cast<std::size_t>(k - k0) * nr + ir];
      out.inside[ir * out.nz + iz] += layer_inside[static_cast<std::size_t>(k - k0) * nr + ir];
    }
  }
  return out;
}

DenseInterior dense_interior(const std::vector<double>& profile, double z0, double dz, double mean_size) {
  DenseInterior d;
  const int n = static_cast<int>(profile.size());
  d.base = d.surface = z0;
  d.bottom = z0 + mean_size, d.top = z0;
  if (n == 0) return d;
  // Smoothed over one particle size: the layering of a bed near a wall or floor oscillates
  // with the particles' period, which a plain threshold would read as holes.
  const int half = std::max(0, static_cast<int>(std::lround(0.5 * mean_size / dz)));
  std::vector<double> smooth(n, kNaN);
  for (int k = 0; k < n; ++k) {
    double sum = 0;
    int count = 0;
    for (int m = std::max(0, k - half); m <= std::min(n - 1, k + half); ++m)
      if (std::isfinite(profile[m])) sum += profile[m], ++count;
    if (count) smooth[k] = sum / count;
  }
  const auto centre = [&](int k) { return z0 + (k + 0.5) * dz; };
  const auto edges = [&](double level) {
    int lo = -1, hi = -1;
    for (int k = 0; k < n; ++k)
      if (std::isfinite(smooth[k]) && smooth[k] >= level) {
        if (lo < 0) lo = k;
        hi = k;
      }
    d.base = lo <= 0 ? z0 : z0 + lo * dz;
    d.surface = hi < 0 ? z0 : z0 + (hi + 1) * dz;
  };
  // A first level from the densest slab, then the plateau between the edges it gives (the
  // air above the bed, or below a bed held off the floor, would pull a median down).
  double p0 = -INFINITY;
  for (double f : smooth)
    if (std::isfinite(f)) p0 = std::max(p0, f);
  if (!(p0 > 0)) return d;
  edges(0.5 * p0);
  std::vector<double> v;
  for (int k = 0; k < n; ++k)
    if (centre(k) >= d.base + mean_size && centre(k) <= d.surface - mean_size) v.push_back(smooth[k]);
  d.plateau = finite_median(v);
  if (!std::isfinite(d.plateau)) d.plateau = p0;
  edges(0.5 * d.plateau);
  d.bottom = d.base + mean_size;
  d.top = d.surface - mean_size;
  return d;
}

}  // namespace pd
