#pragma once
// Internal to libgeom: the pieces of cement_geometry (cement_bonds.cpp, cement_clogs.cpp,
// cement_growth.cpp, cement_geometry.cpp).
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "boolean_util.hpp"
#include "geom/cement_geometry.hpp"
#include "geom/mesh.hpp"
#include "geom/splitmix64.hpp"
#include "geom/star_radius.hpp"
#include "geom/surface_query.hpp"

namespace geom::cement {

using detail::Box;
using detail::box_of;

constexpr double kInf = std::numeric_limits<double>::infinity();

using geom::splitmix64;
/// An independent stream for one purpose (`what`) and item (`index`) of a seed.
inline std::mt19937_64 stream(std::uint64_t seed, std::uint64_t what, std::uint64_t index = 0) {
  return std::mt19937_64(splitmix64(splitmix64(splitmix64(seed) + what) + index));
}
/// A fraction as a percentage for messages ("47.9 %").
inline std::string pct(double f) {
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * f << " %";
  return s.str();
}
/// Uniform double in [0, 1) (STYLE: our own mapping, not std::uniform_real_distribution).
inline double u01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// One bond: a polygonal cylinder from end_a to end_b (inside rocks a and b).
struct Bond {
  int a = -1, b = -1;
  double gap = 0;                       // closest distance of the surfaces [m]
  double area = 0;                      // contact area [m²]
  double rho = 0;                       // base radius sqrt(area/π) [m]
  double cap = 0;                       // largest radius [m]
  std::array<double, 3> xa{}, xb{};     // closest points on a and b [m]
  std::array<double, 3> end_a{}, end_b{};
  std::array<double, 3> e{}, u{}, w{};  // unit axis and the polygon's frame (u × w = e)
  double length = 0;                    // |end_b − end_a| [m]
  double chord_a = 0, chord_b = 0;      // chord of each rock along the axis from xa, xb [m]
  std::array<double, 3> axis{};         // unit axis xa → xb before the jitter
  std::array<double, 3> jitter_a{}, jitter_b{};  // of the two ends [m]
  double phase = 0;                     // angle of the first polygon vertex from u [rad]
  bool kept = true;                     // false for a defect (scheme 3)
  Box box;                              // of the cylinder at radius cap
};

/// All bonds between rocks closer than opt.bond_gap (see cement_geometry for the rules).
/// Deterministic: pairs in (a, b) order, each pair's jitter from its own stream.
std::vector<Bond> find_bonds(const std::vector<Mesh>& rocks, const SurfaceQuery& query,
                             const CementOptions& opt);

/// Places the bond's ends depth_a inside rock a and depth_b inside rock b along its axis
/// (plus the jitter) and updates its frame, length and box.
void set_bond_ends(Bond& b, double depth_a, double depth_b);

/// Factor s at which bond b, of radius s·rho (its cap aside), reaches p: the polygon's gauge;
/// kInf beyond the ends or beyond the cap.
double bond_gauge(const Bond& b, int segments, const double p[3]);

/// The bond's closed surface at circumradius `radius`.
Mesh bond_mesh(const Bond& b, int segments, double radius);

/// One clog burgeon: a rockgen shape about `centre`, base size 0.6–1 × clog_base_size.
struct Clog {
  std::array<double, 3> centre{};
  Mesh base;                            // vertices relative to the centre, scale 1 [m]
  StarRadius shape;                     // of `base`, about the origin
};

/// `count` burgeons at the given centres (#count×3), shapes from the seed.
std::vector<Clog> make_clogs(const std::vector<double>& centres, int level, double base_size,
                             std::uint64_t seed);

/// The burgeon's closed surface at growth factor s.
Mesh clog_mesh(const Clog& c, double s);

/// A box (12 triangles, outward) with centre c, unit axes a0, a1, a2 and half-extents h.
Mesh oriented_box(const std::array<double, 3>& c, const std::array<std::array<double, 3>, 3>& axes,
                  const std::array<double, 3>& h);

/// Uniform grid of buckets over a box, each listing the items whose box meets it.
class Buckets {
 public:
  Buckets(const Box& domain, double cell);
  void add(int item, const Box& b);
  void finish();  // builds the CSR; add() no more
  /// Items whose box may hold p (empty span outside the domain).
  std::pair<const int*, const int*> at(const double p[3]) const;

 private:
  Box domain_;
  double cell_;
  std::array<int, 3> n_{};
  std::vector<std::pair<int, int>> entries_;  // (cell, item)
  std::vector<int> offset_, items_;
  long index(const double p[3]) const;
};

/// Void points of a lattice in the sample: spacing h, offset (0..1)·h per axis.
struct VoidLattice {
  std::vector<double> x;   // #N×3 points in the sample and in no rock [m]
  std::size_t in_sample = 0;  // lattice points in the sample (rock or void)
};
VoidLattice void_lattice(const SurfaceQuery& rocks, const SampleCylinder& cyl, double h,
                         const std::array<double, 3>& offset);

/// Smallest factor s with exactly `need` of the values below it: halfway between the
/// need-th and (need+1)-th smallest; kInf when fewer than `need` are finite.
double factor_for(std::vector<double> tau, std::size_t need);

/// The cement of CementOptions::fill_voids: every void of the cylinder (cement_fill.cpp).
CementGeometry fill_geometry(const CementInput& in, const CementOptions& opt);

}  // namespace geom::cement
