#include "pd/solid_bond_filter.hpp"

#include <cmath>
#include <memory>

#include "geom/surface_query.hpp"

namespace pd {

namespace {

struct FilterData {
  explicit FilterData(const std::vector<geom::Mesh>& meshes) : query(meshes) {}
  geom::SurfaceQuery query;
  std::vector<double> x;           // #N×3 positions (copied: the predicate outlives the model)
  std::vector<int> body;           // #N
  std::vector<double> clearance;   // #N distance to the own body's surface [m] (≤ δ)
  std::vector<std::uint8_t> skip;  // #B 1: never query (platen, or no surface)
};

}  // namespace

BondFilter solid_bond_filter(const Model& model, double horizon) {
  const std::size_t N = model.points.size();
  const std::size_t B = model.bodies.size();
  auto d = std::make_shared<FilterData>(model.bodies.surface);
  d->x = model.points.x;
  d->body = model.points.body;
  d->skip.resize(B);
  for (std::size_t b = 0; b < B; ++b)
    d->skip[b] = model.bodies.kind[b] == static_cast<int>(BodyKind::platen) ||
                 model.bodies.surface[b].num_faces() == 0;
  d->clearance.resize(N);
  // A bounded query is fast (Embree culls by distance); beyond δ every bond is short enough.
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::size_t i = 0; i < N; ++i) {
    const int b = d->body[i];
    if (d->skip[b]) {
      d->clearance[i] = INFINITY;
      continue;
    }
    auto c = d->query.closest(&d->x[3 * i], horizon, b);
    d->clearance[i] = c.body < 0 ? horizon : c.distance;
  }
  return [d](std::size_t i, std::size_t j) {
    const int bi = d->body[i], bj = d->body[j];
    if (bi == bj) {
      if (d->skip[bi]) return true;
      const double* a = &d->x[3 * i];
      const double* b = &d->x[3 * j];
      const double len = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                   (a[2] - b[2]) * (a[2] - b[2]));
      // The open ball of radius clearance about a point lies inside its body.
      if (len < d->clearance[i] || len < d->clearance[j]) return true;
    } else if (d->skip[bi] || d->skip[bj]) {
      return true;
    }
    return d->query.segment_stays_in_solid(&d->x[3 * i], &d->x[3 * j], bi);
  };
}

}  // namespace pd
