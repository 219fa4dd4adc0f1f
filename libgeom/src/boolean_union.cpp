#include "geom/boolean_union.hpp"

#include <algorithm>
#include <cstdint>
#include <exception>

#include "boolean_util.hpp"
#include "geom/boolean.hpp"
#include "union_find.hpp"

namespace geom {

namespace {

// Interleaves the low 21 bits of x, y, z.
std::uint64_t morton(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  auto spread = [](std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  return spread(x) | spread(y) << 1 | spread(z) << 2;
}

// The tree union of one group of parts (see union_all); `parallel`: OpenMP over the pairs.
Mesh tree_union(std::vector<Mesh> level, std::vector<detail::Box> boxes, bool parallel) {
  detail::Box all;
  for (const auto& b : boxes) all.add(b);
  // Morton order of the box centres (ties by input order: deterministic).
  std::vector<std::pair<std::uint64_t, std::size_t>> key(level.size());
  for (std::size_t i = 0; i < level.size(); ++i) {
    std::uint32_t q[3];
    for (int d = 0; d < 3; ++d) {
      const double extent = std::max(all.hi[d] - all.lo[d], 1e-300);
      const double c = 0.5 * (boxes[i].lo[d] + boxes[i].hi[d]);
      q[d] = static_cast<std::uint32_t>(std::clamp((c - all.lo[d]) / extent, 0.0, 1.0) * 2097151.0);
    }
    key[i] = {morton(q[0], q[1], q[2]), i};
  }
  std::sort(key.begin(), key.end());
  {
    std::vector<Mesh> ordered;
    std::vector<detail::Box> ob;
    for (const auto& k : key) ordered.push_back(std::move(level[k.second])), ob.push_back(boxes[k.second]);
    level = std::move(ordered);
    boxes = std::move(ob);
  }
  while (level.size() > 1) {
    const std::size_t pairs = level.size() / 2;
    std::vector<Mesh> next(pairs + level.size() % 2);
    std::vector<detail::Box> next_box(next.size());
    std::vector<std::exception_ptr> error(pairs);
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
    for (std::size_t i = 0; i < pairs; ++i) {
      try {
        const Mesh& a = level[2 * i];
        const Mesh& b = level[2 * i + 1];
        if (!boxes[2 * i].near(boxes[2 * i + 1])) {
          next[i] = a;
          detail::append(next[i], b);
        } else {
          next[i] = mesh_boolean(a, b, BooleanOp::unite);
        }
        next_box[i] = boxes[2 * i];
        next_box[i].add(boxes[2 * i + 1]);
      } catch (...) {
        error[i] = std::current_exception();
      }
    }
    for (auto& e : error)
      if (e) std::rethrow_exception(e);
    if (level.size() % 2) next.back() = std::move(level.back()), next_box.back() = boxes.back();
    level = std::move(next);
    boxes = std::move(next_box);
  }
  return std::move(level.front());
}

}  // namespace

Mesh union_all(const std::vector<Mesh>& parts) {
  std::vector<int> index;
  std::vector<detail::Box> boxes;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (parts[i].num_faces() > 0) index.push_back(int(i)), boxes.push_back(detail::box_of(parts[i]));
  const int n = static_cast<int>(index.size());
  if (n == 0) return {};
  // Groups of parts linked by overlapping boxes: only parts of one group can meet.
  UnionFind uf(n);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return boxes[a].lo[0] < boxes[b].lo[0]; });
  for (int p = 0; p < n; ++p)
    for (int q = p + 1; q < n && boxes[order[q]].lo[0] <= boxes[order[p]].hi[0]; ++q)
      if (boxes[order[p]].near(boxes[order[q]])) uf.unite(order[p], order[q]);
  std::vector<int> group_of(n, -1);
  std::vector<std::vector<int>> groups;
  for (int i = 0; i < n; ++i) {
    const int r = uf.find(i);
    if (group_of[r] < 0) group_of[r] = int(groups.size()), groups.emplace_back();
    groups[group_of[r]].push_back(i);
  }
  std::vector<Mesh> result(groups.size());
  std::vector<std::exception_ptr> error(groups.size());
  const bool one = groups.size() == 1;
#pragma omp parallel for schedule(dynamic, 1) if (!one)
  for (std::size_t g = 0; g < groups.size(); ++g) {
    try {
      if (groups[g].size() == 1) {
        result[g] = parts[index[groups[g][0]]];
        continue;
      }
      std::vector<Mesh> level;
      std::vector<detail::Box> b;
      for (int i : groups[g]) level.push_back(parts[index[i]]), b.push_back(boxes[i]);
      result[g] = tree_union(std::move(level), std::move(b), one);
    } catch (...) {
      error[g] = std::current_exception();
    }
  }
  for (auto& e : error)
    if (e) std::rethrow_exception(e);
  Mesh out;
  for (const Mesh& m : result) detail::append(out, m);
  return out;
}

}  // namespace geom
