// The cement's points (cement_steps.hpp; docs/cement.md): each cement solid discretised
// like the rocks, clipped at the sample lattice's top, thinned where it meets the rocks, and
// the points left inside a rock counted.
#include <algorithm>
#include <cmath>
#include <exception>
#include <unordered_map>

#include "cement_steps.hpp"
#include "geom/fill_points.hpp"
#include "geom/surface_query.hpp"

namespace pd::cement_detail {

namespace {

// Thinning at the interface: cement points closer than d = opt.min_point_distance × h to a
// rock point are removed and their volume is shared by the body's other points (mass kept).
// A body keeps at least its point farthest from the rocks.
void thin_at_rocks(std::vector<geom::PointSample>& cement_points, const Model& in, const std::vector<RockBody>& rocks,
                   const CementSampleOptions& opt, CementSummary& sum) {
  const double d = opt.min_point_distance * opt.spacing;
  std::vector<double> rx;
  for (const auto& r : rocks) {
    if (!r.whole) rx.insert(rx.end(), r.points.x.begin(), r.points.x.end());
    else
      for (std::size_t i = 0; i < in.points.size(); ++i)
        if (in.points.body[i] == r.source) rx.insert(rx.end(), &in.points.x[3 * i], &in.points.x[3 * i] + 3);
  }
  auto cell = [&](const double* p, int k) { return static_cast<long long>(std::floor(p[k] / d)); };
  auto key = [](long long i, long long j, long long k) { return (i * 73856093LL) ^ (j * 19349663LL) ^ (k * 83492791LL); };
  std::unordered_multimap<long long, std::size_t> grid;
  grid.reserve(rx.size() / 3);
  for (std::size_t i = 0; i < rx.size() / 3; ++i) grid.emplace(key(cell(&rx[3 * i], 0), cell(&rx[3 * i], 1), cell(&rx[3 * i], 2)), i);
  auto nearest = [&](const double* p) {
    double best = INFINITY;
    const long long ci = cell(p, 0), cj = cell(p, 1), ck = cell(p, 2);
    for (long long a = -1; a <= 1; ++a)
      for (long long b = -1; b <= 1; ++b)
        for (long long c = -1; c <= 1; ++c) {
          auto range = grid.equal_range(key(ci + a, cj + b, ck + c));
          for (auto it = range.first; it != range.second; ++it) {
            const double* q = &rx[3 * it->second];
            best = std::min(best, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
          }
        }
    return best;
  };
  for (auto& cp : cement_points) {
    std::vector<double> dist(cp.size());
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < cp.size(); ++i) dist[i] = nearest(&cp.x[3 * i]);
    geom::PointSample kept;
    double total = 0, left = 0;
    for (std::size_t i = 0; i < cp.size(); ++i) {
      total += cp.volume[i];
      if (dist[i] < d) {
        ++sum.cement_points_thinned;
        continue;
      }
      append_point(kept, cp, i);
      left += cp.volume[i];
    }
    if (kept.size() == 0) {  // a sliver wholly within d of the rocks: dropped by sample_model
      cp = std::move(kept);
      continue;
    }
    for (double& v : kept.volume) v *= total / left;
    kept.volume_correction = cp.volume_correction * total / left;
    kept.uncorrected_volume_error = cp.uncorrected_volume_error;
    cp = std::move(kept);
  }
}

}  // namespace

std::vector<geom::PointSample> cement_points(const Model& in, const std::vector<RockBody>& rocks,
                                             const geom::CementInput& ci, const geom::CementGeometry& g,
                                             const CementSampleOptions& opt, const ParticleOptions& po,
                                             double grid_top, CementSummary& sum) {
  // A filled sample's one solid is the cylinder with the rocks as cavities, which overlapping
  // rocks make self-intersect: its points are the lattice points in the cylinder and in no
  // rock (fill_points), directly.
  ParticleOptions pc = po;
  pc.method = opt.cement_method;
  std::vector<geom::PointSample> cement_points(g.solids.size());
  std::vector<int> refined(g.solids.size(), 0);
  if (opt.cement.fill_voids) {
    cement_points.front() = geom::fill_points(ci.rocks, ci.cylinder, {opt.spacing, po.lattice_origin});
  } else {
    std::vector<std::exception_ptr> error(g.solids.size(), nullptr);
    // A body below the resolution gets no points (CementSampleOptions::min_cement_body);
    // sample_model drops it and counts its volume.
    const double v_min = opt.min_cement_body * opt.spacing * opt.spacing * opt.spacing;
    for (double v : g.volume) sum.cement_bodies_too_small += v < v_min;
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t c = 0; c < g.solids.size(); ++c) {
      if (g.volume[c] < v_min) continue;
      try {
        cement_points[c] = points_for(g.solids[c], pc, &refined[c]);
      } catch (...) {
        error[c] = std::current_exception();
      }
    }
    for (auto& e : error)
      if (e) std::rethrow_exception(e);
  }
  for (int r : refined) sum.cement_bodies_refined += r;
  // A body that only a finer lattice could point is below the resolution: with
  // drop_unresolved it gets none, and sample_model drops it and counts its volume.
  if (opt.drop_unresolved)
    for (std::size_t c = 0; c < cement_points.size(); ++c)
      if (refined[c]) cement_points[c] = {}, ++sum.cement_bodies_unresolved;
  if (opt.truncate && opt.cement_method == "lattice")
    for (auto& cp : cement_points) sum.points_above_top += clip_above(cp, grid_top);
  if (opt.min_point_distance > 0) thin_at_rocks(cement_points, in, rocks, opt, sum);
  {
    const geom::SurfaceQuery rock_query(ci.rocks);
    for (const auto& s : cement_points) {
      std::size_t bad = 0;
#pragma omp parallel for reduction(+ : bad)
      for (std::size_t i = 0; i < s.size(); ++i) bad += rock_query.inside(&s.x[3 * i]) >= 0;
      sum.cement_points_in_rock += bad;
    }
  }
  return cement_points;
}

}  // namespace pd::cement_detail
