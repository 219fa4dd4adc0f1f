// Clog burgeons of schemes 2 and 3 (paper §4.3.2–3), grids and small shapes.
#include <algorithm>
#include <cmath>

#include "cement_internal.hpp"
#include "geom/error.hpp"
#include "geom/rockgen.hpp"

namespace geom::cement {

std::vector<Clog> make_clogs(const std::vector<double>& centres, int level, double base_size,
                             std::uint64_t seed) {
  const int count = static_cast<int>(centres.size() / 3);
  std::vector<Clog> out;
  if (count == 0) return out;
  // Irregular burgeons: rockgen's NIST-fitted shapes (random orientation), equivalent
  // diameters uniform in 0.6–1 × base_size, so that they grow at different rates.
  RockgenOptions ro;
  ro.count = count;
  ro.esd_min = 0.6 * base_size;
  ro.esd_max = base_size;
  ro.seed = splitmix64(seed + 0x636c6f67);  // "clog"
  ro.level = level;
  RockgenStats stats;
  std::vector<Mesh> shapes = generate_rocks(ro, &stats);
  out.reserve(count);
  for (int k = 0; k < count; ++k) {
    Mesh base = std::move(shapes[k]);
    for (std::size_t v = 0; v < base.num_vertices(); ++v)
      for (int d = 0; d < 3; ++d) base.V[3 * v + d] -= stats.star_centre[k][d];
    StarRadius shape(base, {0, 0, 0});
    out.push_back(Clog{{centres[3 * k], centres[3 * k + 1], centres[3 * k + 2]}, std::move(base), std::move(shape)});
  }
  return out;
}

Mesh clog_mesh(const Clog& c, double s) {
  Mesh m = c.base;
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    for (int d = 0; d < 3; ++d) m.V[3 * v + d] = c.centre[d] + s * c.base.V[3 * v + d];
  return m;
}

Mesh oriented_box(const std::array<double, 3>& c, const std::array<std::array<double, 3>, 3>& a,
                  const std::array<double, 3>& h) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    const double s0 = (i & 1) ? 1 : -1, s1 = (i & 2) ? 1 : -1, s2 = (i & 4) ? 1 : -1;
    for (int d = 0; d < 3; ++d) m.V.push_back(c[d] + s0 * h[0] * a[0][d] + s1 * h[1] * a[1][d] + s2 * h[2] * a[2][d]);
  }
  // Vertex i has bit k set when it lies on the + side of axis k; faces counter-clockwise
  // seen from outside for a right-handed frame (a0 × a1 = a2).
  m.F = {0, 2, 3, 0, 3, 1,  4, 5, 7, 4, 7, 6,  0, 1, 5, 0, 5, 4,
         2, 6, 7, 2, 7, 3,  0, 4, 6, 0, 6, 2,  1, 3, 7, 1, 7, 5};
  return m;
}

Buckets::Buckets(const Box& domain, double cell) : domain_(domain), cell_(cell) {
  for (int d = 0; d < 3; ++d)
    n_[d] = std::max(1, static_cast<int>(std::ceil((domain.hi[d] - domain.lo[d]) / cell)));
}

long Buckets::index(const double p[3]) const {
  int c[3];
  for (int d = 0; d < 3; ++d) {
    c[d] = static_cast<int>(std::floor((p[d] - domain_.lo[d]) / cell_));
    if (c[d] < 0 || c[d] >= n_[d]) return -1;
  }
  return (long(c[2]) * n_[1] + c[1]) * n_[0] + c[0];
}

void Buckets::add(int item, const Box& b) {
  int lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::max(0, static_cast<int>(std::floor((b.lo[d] - domain_.lo[d]) / cell_)));
    hi[d] = std::min(n_[d] - 1, static_cast<int>(std::floor((b.hi[d] - domain_.lo[d]) / cell_)));
  }
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) entries_.emplace_back(int((long(k) * n_[1] + j) * n_[0] + i), item);
}

void Buckets::finish() {
  std::sort(entries_.begin(), entries_.end());
  offset_.assign(std::size_t(n_[0]) * n_[1] * n_[2] + 1, 0);
  for (const auto& e : entries_) ++offset_[e.first + 1];
  for (std::size_t c = 1; c < offset_.size(); ++c) offset_[c] += offset_[c - 1];
  items_.resize(entries_.size());
  for (std::size_t k = 0; k < entries_.size(); ++k) items_[k] = entries_[k].second;
  entries_.clear();
  entries_.shrink_to_fit();
}

std::pair<const int*, const int*> Buckets::at(const double p[3]) const {
  const long c = index(p);
  if (c < 0) return {nullptr, nullptr};
  return {items_.data() + offset_[c], items_.data() + offset_[c + 1]};
}

}  // namespace geom::cement
