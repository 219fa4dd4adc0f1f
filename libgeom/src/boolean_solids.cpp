#include "geom/boolean_solids.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "boolean_util.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/surface_query.hpp"
#include "union_find.hpp"

namespace geom {

namespace {

// The faces `faces` of `mesh` as their own mesh, vertices renumbered in order of use.
Mesh extract(const Mesh& mesh, const std::vector<int>& faces) {
  Mesh out;
  std::unordered_map<int, int> id;
  id.reserve(faces.size() * 2);
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F[3 * f + k];
      auto [it, fresh] = id.emplace(v, int(out.num_vertices()));
      if (fresh) out.V.insert(out.V.end(), &mesh.V[3 * v], &mesh.V[3 * v] + 3);
      out.F.push_back(it->second);
    }
  return out;
}

}  // namespace

std::vector<Mesh> split_solids(const Mesh& mesh) {
  const int nf = static_cast<int>(mesh.num_faces());
  if (nf == 0) return {};
  // Faces sharing an edge belong to one shell (a vertex shared by two shells does not join them).
  UnionFind uf(nf);
  std::unordered_map<std::uint64_t, int> edge;
  edge.reserve(3 * nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = std::uint32_t(mesh.F[3 * f + k]), b = std::uint32_t(mesh.F[3 * f + (k + 1) % 3]);
      const std::uint64_t key = a < b ? (a << 32 | b) : (b << 32 | a);
      auto [it, fresh] = edge.emplace(key, f);
      if (!fresh) uf.unite(f, it->second);
    }
  std::vector<int> shell_of(nf), root_shell(nf, -1);
  std::vector<std::vector<int>> shell_faces;
  for (int f = 0; f < nf; ++f) {
    const int r = uf.find(f);
    if (root_shell[r] < 0) root_shell[r] = int(shell_faces.size()), shell_faces.emplace_back();
    shell_faces[root_shell[r]].push_back(f);
  }
  std::vector<Mesh> shells;
  std::vector<double> volume;
  for (const auto& faces : shell_faces) {
    shells.push_back(extract(mesh, faces));
    volume.push_back(enclosed_volume(shells.back()));
  }
  std::vector<int> outer;
  for (std::size_t s = 0; s < shells.size(); ++s)
    if (volume[s] > 0) outer.push_back(int(s));
  std::vector<Mesh> solids;
  for (int s : outer) solids.push_back(shells[s]);
  bool cavities = false;
  for (double v : volume) cavities = cavities || v <= 0;
  if (!cavities) return solids;
  std::vector<Mesh> outer_meshes;
  std::vector<detail::Box> outer_box;
  for (int s : outer) outer_meshes.push_back(shells[s]), outer_box.push_back(detail::box_of(shells[s]));
  const SurfaceQuery query(outer_meshes);
  for (std::size_t s = 0; s < shells.size(); ++s) {
    if (volume[s] > 0) continue;
    const double* p = &shells[s].V[0];
    int best = -1;
    for (std::size_t k = 0; k < outer.size(); ++k)
      if (outer_box[k].contains(p) && query.inside(p, int(k)) &&
          (best < 0 || volume[outer[k]] < volume[outer[best]]))
        best = int(k);
    if (best < 0)
      throw std::runtime_error("split_solids: an inward-oriented shell of " +
                               std::to_string(shells[s].num_faces()) +
                               " faces lies in no solid; the surface is not a valid solid");
    detail::append(solids[best], shells[s]);
  }
  return solids;
}

}  // namespace geom
