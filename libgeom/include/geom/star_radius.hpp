#pragma once
/// @file star_radius.hpp
/// Radius and gauge of a star-shaped surface meshed on an icosphere (generated rocks, cement
/// clog burgeons): an exact point-in-body test for the mesh as drawn, at the cost of a few
/// dozen dot products, without building a BVH.
#include <array>
#include <vector>

#include "geom/mesh.hpp"

namespace geom {

/// A closed surface star-shaped about `centre` whose faces are those of icosphere(L) for
/// some level L (vertex i on the ray from the centre through the image of icosphere vertex i
/// under one rotation; e.g. every mesh of generate_rocks about its star centre). The
/// icosphere's faces nest: face f of level l is split into faces 4f..4f+3 of level l + 1,
/// whose corners are the level-l corners and edge midpoints on the same great circles, so the
/// face whose cone holds a direction is found by descending the levels (20 + 4 L tests), and
/// the ray meets that face's plane at the mesh radius.
class StarRadius {
 public:
  /// @param[in] mesh   #V×3 vertices [m], F equal to icosphere(L).F for some L in 0..5
  /// @param[in] centre point about which the mesh is star-shaped [m]
  /// @throws InputError when F is not an icosphere's face list or a vertex is at the centre
  StarRadius(const Mesh& mesh, const std::array<double, 3>& centre);

  /// Distance from the centre to the surface along direction d [m].
  /// @param[in] d 3 components, any non-zero length
  double radius(const double d[3]) const;

  /// |p − c| / radius(p − c) [-]: below 1 inside, 1 on the surface, 0 at the centre. The body
  /// scaled by s about its centre contains p exactly when gauge(p) < s.
  /// @param[in] p 3 coordinates [m]
  double gauge(const double p[3]) const;

  /// Largest vertex distance from the centre [m] (the body lies in that ball).
  double max_radius() const { return max_radius_; }
  const std::array<double, 3>& centre() const { return centre_; }

 private:
  std::array<double, 3> centre_;
  std::vector<double> V_;                 // #V×3 vertices relative to the centre [m]
  std::vector<double> dir_;               // #V×3 unit directions of the vertices
  std::vector<const std::vector<int>*> F_;  // faces of icosphere levels 0..L
  std::vector<std::vector<double>> edge_;   // per level, #F×3×3 edge-plane normals d_a × d_b
  std::vector<double> normal_;              // #F×3 (unnormalised) face normals, level L
  double max_radius_ = 0;
};

}  // namespace geom
