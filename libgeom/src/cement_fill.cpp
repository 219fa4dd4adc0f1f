// The fully cemented sample (CementOptions::fill_voids; docs/cement.md, "Filled voids"): the
// cement is the sample cylinder less the rocks, with no Boolean. Its surface is the prism
// with every rock's surface, turned inward, as a cavity; its volume is π R² H − Σ V_rock.
#include <cmath>
#include <string>
#include <utility>

#include "cement_internal.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/lattice_volume.hpp"

namespace geom::cement {

namespace {

// Farthest a target may lie from the fill's fraction: it names the paper's point the sample
// stands for (scheme 1's 50 %, rock 0.50 ± 0.02); the list's next point, 30 %, is 0.2 away.
constexpr double kTargetTolerance = 0.1;

// The cement's boundary: the prism (outward) and each rock's surface with its faces turned
// (outward of the cement, into the rock). Where the cement meets a rock its faces are the
// rock's own, so pdsolve's bond filter sees the shared faces of an interface (DESIGN §3.3)
// as for the Boolean schemes; a piece's cut faces lie on the prism's, which no segment
// between two points of the sample crosses (the prism is convex).
Mesh fill_surface(const std::vector<Mesh>& rocks, const SampleCylinder& cyl) {
  Mesh out = cyl.mesh();
  for (const Mesh& r : rocks) {
    Mesh turned = r;
    for (std::size_t f = 0; f < turned.num_faces(); ++f) std::swap(turned.F[3 * f + 1], turned.F[3 * f + 2]);
    detail::append(out, turned);
  }
  return out;
}

}  // namespace

CementGeometry fill_geometry(const CementInput& in, const CementOptions& opt) {
  const SampleCylinder& cyl = in.cylinder;
  CementGeometry out;
  out.target_fraction = opt.cement_fraction;
  double rock = 0;
  for (const Mesh& r : in.rocks) rock += enclosed_volume(r);
  // Rocks of a packing that overlap a little share their lens: it counts in both rock volumes
  // and in no cement, so cement + rock = the cylinder exactly (the lattice check below sees
  // the union; the lens is ~1e-4 of the sample).
  const double volume = cyl.volume() - rock;
  if (!(volume > 0)) throw InputError("the rocks fill the sample cylinder: no void to fill");
  out.solids.push_back(fill_surface(in.rocks, cyl));
  out.volume.push_back(volume);
  out.cement_fraction = volume / cyl.volume();
  // Every rock's surface inside the cylinder bounds the cement.
  out.touch_offset = {0, static_cast<int>(in.rocks.size())};
  for (std::size_t r = 0; r < in.rocks.size(); ++r) out.touch_rock.push_back(static_cast<int>(r));
  if (std::abs(opt.cement_fraction - out.cement_fraction) > kTargetTolerance)
    throw InputError("--fill-voids fills every void of this sample: its cement fraction is its void fraction " +
                     pct(out.cement_fraction) + ", not the " + pct(opt.cement_fraction) +
                     " of --cement-fraction, which then names the paper's fraction the sample stands for (scheme "
                     "1's 50 %) and must lie within 0.1 of it: give --cement-fraction 0.5, or leave --fill-voids out");
  // Cross-check, as for the other schemes: the lattice points in no rock (random offset).
  std::mt19937_64 rng = stream(opt.seed, 2);
  const std::array<double, 3> offset{u01(rng), u01(rng), u01(rng)};
  const LatticeCount count = lattice_volume(in.rocks, cyl, opt.lattice_spacing, offset);
  out.lattice_points = count.in_region;
  out.void_fraction = 1.0 - count.fraction();
  out.lattice_fraction = out.estimated_fraction = out.void_fraction;
  return out;
}

}  // namespace geom::cement
