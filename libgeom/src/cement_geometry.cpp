// cement_geometry: the three schemes of paper §4.3 (see the header and docs/cement.md).
#include "geom/cement_geometry.hpp"
#include "geom/wall_timer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

#include "cement_internal.hpp"
#include "geom/boolean.hpp"
#include "geom/boolean_solids.hpp"
#include "geom/boolean_subtract.hpp"
#include "geom/boolean_union.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/lattice_volume.hpp"
#include "triangle_geometry.hpp"

namespace geom {

namespace {

using cement::kInf;
using cement::pct;
using detail::Box;

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_options(const CementOptions& o) {
  if (o.scheme != "bonds" && o.scheme != "clogs" && o.scheme != "clogs-defects")
    throw InputError("scheme '" + o.scheme + "': use bonds, clogs or clogs-defects");
  if (o.fill_voids && o.scheme != "bonds")
    throw InputError("--fill-voids fills every void with cement, the paper's scheme 1 at 50 %: use it with --scheme "
                     "bonds, not " + o.scheme);
  if (!(o.cement_fraction > 0 && o.cement_fraction < 1))
    throw InputError("--cement-fraction " + std::to_string(o.cement_fraction) + " must lie in (0, 1)");
  if (!(o.bond_gap > 0) || !std::isfinite(o.bond_gap))
    throw InputError("--bond-gap must be a positive length in metres");
  if (o.scheme != "bonds" && !(o.initial_bond_fraction > 0 && o.initial_bond_fraction < o.cement_fraction))
    throw InputError("scheme " + o.scheme + ": the cement fraction " + pct(o.cement_fraction) +
                     " must exceed the initial bond fraction " + pct(o.initial_bond_fraction) +
                     " (lower --initial-bond-fraction or use --scheme bonds)");
  if (!(o.max_bond_radius_ratio > 0) || !(o.bond_depth_ratio > 0 && o.bond_depth_ratio < 1))
    throw InputError("bond radius ratio must be positive and bond depth ratio in (0, 1)");
  if (o.bond_segments < 8) throw InputError("bond segments must be at least 8");
  if (!(o.lattice_spacing > 0)) throw InputError("lattice spacing must be positive");
  if (o.clog_count < 0 || !(o.clog_void_per_burgeon > 0)) throw InputError("clog count must be ≥ 0, void per burgeon > 0");
  if (o.clog_level < 1 || o.clog_level > 5) throw InputError("clog level must lie in 1..5");
  if (!(o.band_width > 0) || !(o.defect_fraction >= 0 && o.defect_fraction <= 1) ||
      !(o.band_max_tilt >= 0 && o.band_max_tilt <= 90))
    throw InputError("band width must be positive, defect fraction in [0, 1], band tilt in [0, 90] deg");
}

// Minimum over the buckets' items of gauge(item, p), for every point (OpenMP, per point).
template <class Gauge>
std::vector<double> min_gauge(const std::vector<double>& x, const std::vector<char>* skip,
                              const cement::Buckets& buckets, Gauge gauge) {
  const std::size_t n = x.size() / 3;
  std::vector<double> tau(n, kInf);
#pragma omp parallel for schedule(static, 4096)
  for (std::size_t i = 0; i < n; ++i) {
    if (skip && (*skip)[i]) continue;
    const double* p = &x[3 * i];
    auto [first, last] = buckets.at(p);
    double best = kInf;
    for (const int* it = first; it != last; ++it) best = gauge(*it, p, best);
    tau[i] = best;
  }
  return tau;
}

// The sample's void lattice (cement_geometry's step 2) and the box of the cylinder.
struct SampleLattice {
  cement::VoidLattice lattice;
  std::size_t N = 0;   // lattice points in the sample
  std::size_t nv = 0;  // of them in the void (lattice.x holds these)
  Box domain;
};

// Buckets of 4 mm: the gauges' search cells.
constexpr double kCell = 4e-3;

SampleLattice sample_lattice(const SurfaceQuery& rock_query, const SampleCylinder& cyl, const CementOptions& opt,
                             std::mt19937_64& rng, CementGeometry& out) {
  SampleLattice L;
  // Random offset: no alignment with the rocks or the cylinder.
  const std::array<double, 3> offset{cement::u01(rng), cement::u01(rng), cement::u01(rng)};
  L.lattice = cement::void_lattice(rock_query, cyl, opt.lattice_spacing, offset);
  L.N = L.lattice.in_sample, L.nv = L.lattice.x.size() / 3;
  out.lattice_points = L.N;
  out.void_fraction = double(L.nv) / double(L.N);
  if (opt.cement_fraction >= out.void_fraction)
    throw InputError("cement fraction " + pct(opt.cement_fraction) + " exceeds the void fraction " +
                     pct(out.void_fraction) + " of this sample: lower --cement-fraction below it" +
                     (opt.scheme == "bonds" ? " (or fill every void: --fill-voids, the paper's two-phase 50 % sample)" : ""));
  const double R = cyl.polygon_radius();
  const double lo[3] = {cyl.cx - R, cyl.cy - R, cyl.z0}, hi[3] = {cyl.cx + R, cyl.cy + R, cyl.z0 + cyl.height};
  L.domain.add(lo), L.domain.add(hi);
  return L;
}

// The bond gauge of every void point: the smallest radius factor whose bond covers it.
std::vector<double> bond_gauges(const std::vector<cement::Bond>& bonds, const SampleLattice& L, int segments,
                                bool kept_only) {
  cement::Buckets buckets(L.domain, kCell);
  for (std::size_t k = 0; k < bonds.size(); ++k)
    if (!kept_only || bonds[k].kept) buckets.add(int(k), bonds[k].box);
  buckets.finish();
  return min_gauge(L.lattice.x, nullptr, buckets, [&](int k, const double* p, double best) {
    return std::min(best, cement::bond_gauge(bonds[k], segments, p));
  });
}

// Step 3: one factor for all bond radii (scheme 1: to the target; 2, 3: to the initial
// fraction), with the bond ends brought up under the contact once it is known.
// @param[out] tau_b  the void points' bond gauges at the bonds' final ends
// @return the factor s_b
double size_bonds(std::vector<cement::Bond>& bonds, const SampleLattice& L, const CementOptions& opt, bool clogs,
                  std::vector<double>& tau_b) {
  const double bond_target = clogs ? opt.initial_bond_fraction : opt.cement_fraction;
  if (bonds.empty())
    throw InputError("no two rocks of the sample are closer than --bond-gap " + number(opt.bond_gap) +
                     " m: raise it, or check that the input is a packing");
  const std::size_t bond_need = static_cast<std::size_t>(std::llround(bond_target * double(L.N)));
  tau_b = bond_gauges(bonds, L, opt.bond_segments, false);
  double s_b = cement::factor_for(tau_b, bond_need);
  if (std::isfinite(s_b)) {
    // The ends were placed deep (bond_depth_ratio of the chord) while the radius was open.
    // Now bring them up to 1.5 × the radius (+ 0.2 mm) below the contact: the rim of the end
    // disc then stays inside a rock whose surface curves away by r²/2R ≤ r/2 (R ≥ r), while
    // bonds leaving one rock no longer meet deep inside it — which would join them into one
    // large solid and make every subtraction non-local. Then the factor again, for the
    // bonds as they are built.
    for (auto& b : bonds) {
      const double r = std::min(s_b * b.rho, b.cap), depth = 1.5 * r + 2e-4;
      cement::set_bond_ends(b, std::min(opt.bond_depth_ratio * b.chord_a, depth),
                            std::min(opt.bond_depth_ratio * b.chord_b, depth));
    }
    tau_b = bond_gauges(bonds, L, opt.bond_segments, false);
    s_b = cement::factor_for(tau_b, bond_need);
  }
  if (!std::isfinite(s_b)) {
    std::size_t finite = 0;
    for (double t : tau_b) finite += t < kInf;
    throw InputError("scheme " + opt.scheme + ": bonds reach at most " + pct(double(finite) / double(L.N)) +
                     " cement in this sample (each bond radius is capped at " + number(opt.max_bond_radius_ratio) +
                     " x the equivalent diameter of its smaller rock, --max-bond-radius), not the " + pct(bond_target) +
                     " asked: lower the fraction" + (clogs ? "" : " or use --scheme clogs"));
  }
  return s_b;
}

// Scheme 3's clog-free band: a slab of half-width `half` about the plane through `point`.
struct Band {
  bool on = false;
  std::array<double, 3> normal{0, 0, 1}, point{};
  double half = 0;
  bool contains(const double* p) const {
    return std::abs((p[0] - point[0]) * normal[0] + (p[1] - point[1]) * normal[1] + (p[2] - point[2]) * normal[2]) <
           half;
  }
};

// Step 4 (scheme 3): the band through the middle third of the height, its normal uniform on
// the cap of half-angle band_max_tilt about the axis (cos θ uniform), and its defects: bonds
// meeting it lose `kept` (one spanning it always, of the others round(defect_fraction ×
// count) drawn at random).
Band place_band(std::vector<cement::Bond>& bonds, double s_b, const SampleCylinder& cyl, const CementOptions& opt,
                CementGeometry& out) {
  Band band;
  band.on = true;
  band.point = {cyl.cx, cyl.cy, cyl.z0 + 0.5 * cyl.height};
  band.half = 0.5 * opt.band_width;
  std::array<double, 3>& bn = band.normal;
  std::array<double, 3>& b0 = band.point;
  const double half = band.half;
  std::mt19937_64 brng = cement::stream(opt.seed, 3);
  b0[2] = cyl.z0 + cyl.height * (1.0 / 3.0 + cement::u01(brng) / 3.0);
  const double cmin = std::cos(opt.band_max_tilt * std::numbers::pi / 180);
  const double ct = 1.0 - (1.0 - cmin) * cement::u01(brng), st = std::sqrt(std::max(0.0, 1 - ct * ct));
  const double ph = 2 * std::numbers::pi * cement::u01(brng);
  bn = {st * std::cos(ph), st * std::sin(ph), ct};
  out.band_point = b0, out.band_normal = bn, out.band_width = opt.band_width;
  // Bonds meeting the band: their cylinder (at its final radius) reaches into it. One that
  // spans it from side to side would join the two clusters: always a defect.
  std::vector<std::size_t> meeting;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    cement::Bond& b = bonds[k];
    const double r = std::min(s_b * b.rho, b.cap);
    const double da = tri::dot(bn.data(), b.end_a.data()) - tri::dot(bn.data(), b0.data());
    const double db = tri::dot(bn.data(), b.end_b.data()) - tri::dot(bn.data(), b0.data());
    const double en = tri::dot(bn.data(), b.e.data());
    const double spread = r * std::sqrt(std::max(0.0, 1.0 - en * en));
    const double lo = std::min(da, db) - spread, hi = std::max(da, db) + spread;
    if (lo < -half && hi > half) b.kept = false;
    else if (hi > -half && lo < half) meeting.push_back(k);
  }
  const std::size_t drop = static_cast<std::size_t>(std::llround(opt.defect_fraction * double(meeting.size())));
  for (std::size_t d = 0; d < drop; ++d) {
    const std::size_t pick = d + std::min(meeting.size() - d - 1, std::size_t(cement::u01(brng) * double(meeting.size() - d)));
    std::swap(meeting[d], meeting[pick]);
    bonds[meeting[d]].kept = false;
  }
  return band;
}

// Step 5 (schemes 2, 3): burgeons at random void points (scheme 3: outside the band), grown by
// one factor s_c until they hold the cement the bonds left missing.
struct ClogSizing {
  std::vector<cement::Clog> clog;
  double s_c = 0;
  std::size_t need = 0;  // void points the clogs cover
};

ClogSizing size_clogs(const SampleLattice& L, const std::vector<char>& covered, std::size_t n_cov, const Band& band,
                      const SampleCylinder& cyl, const CementOptions& opt, CementGeometry& out) {
  ClogSizing cs;
  const std::size_t nv = L.nv, N = L.N;
  const std::vector<double>& x = L.lattice.x;
  std::vector<std::size_t> eligible;
  for (std::size_t i = 0; i < nv; ++i)
    if (!band.on || !band.contains(&x[3 * i])) eligible.push_back(i);
  const double void_volume = out.void_fraction * cyl.volume();
  const int count = opt.clog_count > 0 ? opt.clog_count
                                       : std::max(2, int(std::lround(void_volume / opt.clog_void_per_burgeon)));
  std::mt19937_64 crng = cement::stream(opt.seed, 4);
  std::vector<double> centres;
  for (int k = 0; k < count; ++k) {
    const std::size_t i = eligible[std::min(eligible.size() - 1, std::size_t(cement::u01(crng) * eligible.size()))];
    centres.insert(centres.end(), &x[3 * i], &x[3 * i] + 3);
  }
  cs.clog = cement::make_clogs(centres, opt.clog_level, out.clog_base_size, opt.seed);
  out.clog_centre = centres;
  double rmax = 0;
  for (const auto& c : cs.clog) rmax = std::max(rmax, c.shape.max_radius());
  const std::size_t need = static_cast<std::size_t>(std::llround(opt.cement_fraction * double(N)));
  cs.need = need > n_cov ? need - n_cov : 0;
  // Gauges are computed within R_cut of a centre; enough once s_c · (largest burgeon
  // radius) ≤ R_cut. Start from three times the radius of equal spheres of the missing
  // volume (half of each burgeon in rock), double until enough.
  const double missing = double(cs.need) / double(N) * cyl.volume();
  double r_cut = 3.0 * std::cbrt(3.0 * 2.0 * missing / (4.0 * std::numbers::pi * count));
  const double diagonal = std::hypot(2 * cyl.polygon_radius(), 2 * cyl.polygon_radius(), cyl.height);
  for (;;) {
    cement::Buckets buckets(L.domain, std::max(kCell, r_cut / 3));
    for (std::size_t k = 0; k < cs.clog.size(); ++k) {
      Box b;
      const double* c = cs.clog[k].centre.data();
      const double lo[3] = {c[0] - r_cut, c[1] - r_cut, c[2] - r_cut};
      const double hi[3] = {c[0] + r_cut, c[1] + r_cut, c[2] + r_cut};
      b.add(lo), b.add(hi);
      buckets.add(int(k), b);
    }
    buckets.finish();
    std::vector<char> skip = covered;
    if (band.on)
      for (std::size_t i = 0; i < nv; ++i) skip[i] = skip[i] || band.contains(&x[3 * i]);
    std::vector<double> tau_c = min_gauge(x, &skip, buckets, [&](int k, const double* p, double best) {
      const cement::Clog& c = cs.clog[k];
      const double q[3] = {p[0] - c.centre[0], p[1] - c.centre[1], p[2] - c.centre[2]};
      const double d = tri::norm(q);
      // gauge ≥ d / max radius: skip burgeons that cannot beat the best so far.
      if (d >= r_cut || d >= best * c.shape.max_radius()) return best;
      return std::min(best, c.shape.gauge(q));
    });
    for (std::size_t i = 0; i < nv; ++i)
      if (skip[i]) tau_c[i] = kInf;
    cs.s_c = cement::factor_for(tau_c, cs.need);
    if (std::isfinite(cs.s_c) && cs.s_c * rmax <= r_cut) break;
    if (r_cut > diagonal) {
      std::size_t finite = 0;
      for (double t : tau_c) finite += t < kInf;
      throw InputError("scheme " + opt.scheme + " reaches at most " + pct(double(n_cov + finite) / double(N)) +
                       " cement in this sample (the clog-free band stays empty), not the " +
                       pct(opt.cement_fraction) + " asked: lower --cement-fraction or narrow --band-width");
    }
    r_cut *= 2;
  }
  return cs;
}

// The united primitives, before the rocks are subtracted: kept bonds at their radii, and the
// clogs (scheme 3: less the band, a thin box reaching beyond the sample on every side).
Mesh united_primitives(const std::vector<cement::Bond>& bonds, const ClogSizing* clogs, const Band& band,
                       const SampleCylinder& cyl, const CementOptions& opt, const CementGeometry& out) {
  std::vector<Mesh> parts;
  for (std::size_t k = 0; k < bonds.size(); ++k)
    if (bonds[k].kept) parts.push_back(cement::bond_mesh(bonds[k], opt.bond_segments, out.bond_radius[k]));
  Mesh united = union_all(parts);
  if (!clogs) return united;
  parts.clear();
  for (const auto& c : clogs->clog) parts.push_back(cement::clog_mesh(c, clogs->s_c));
  Mesh clog_union = union_all(parts);
  if (band.on) {
    const std::array<double, 3>& bn = band.normal;
    double t[3] = {1, 0, 0};
    if (std::abs(bn[0]) > 0.8) t[0] = 0, t[1] = 1;
    std::array<double, 3> a0{}, a1{};
    tri::cross(bn.data(), t, a0.data());
    const double n0 = tri::norm(a0.data());
    for (double& v : a0) v /= n0;
    tri::cross(bn.data(), a0.data(), a1.data());
    const double L = std::hypot(2 * cyl.polygon_radius(), cyl.height);
    clog_union = mesh_boolean(clog_union, cement::oriented_box(band.point, {a0, a1, bn}, {L, L, band.half}),
                              BooleanOp::subtract);
  }
  return union_all({united, clog_union});
}

// Step 6: each solid of the union less the rocks near it (DESIGN §1: local Booleans), cut by
// the cylinder; solids below min_solid_volume dropped. Fills out.solids, volume, fractions.
void build_solids(const Mesh& united, const std::vector<Mesh>& cutters, const SampleCylinder& cyl,
                  const CementOptions& opt, CementGeometry& out) {
  const std::vector<Mesh> primitives = split_solids(united);
  const Mesh cyl_mesh = cyl.mesh();
  const Subtractor subtractor(cutters);
  std::vector<std::vector<Mesh>> pieces(primitives.size());
  std::vector<std::exception_ptr> error(primitives.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    try {
      Mesh c = subtractor.subtract(primitives[k]);
      bool inside = true;
      for (std::size_t v = 0; v < c.num_vertices() && inside; ++v) inside = cyl.contains(&c.V[3 * v]);
      if (!inside) c = mesh_boolean(c, cyl_mesh, BooleanOp::intersect);
      pieces[k] = split_solids(c);
    } catch (...) {
      error[k] = std::current_exception();
    }
  }
  for (auto& e : error)
    if (e) std::rethrow_exception(e);
  double total = 0;
  for (auto& list : pieces)
    for (auto& s : list) {
      const double v = enclosed_volume(s);
      if (v < opt.min_solid_volume) {
        out.dropped_volume += v;
        continue;
      }
      out.solids.push_back(std::move(s));
      out.volume.push_back(v);
      total += v;
    }
  out.cement_fraction = total / cyl.volume();
}

// Step 7: which rocks each solid meets: its vertices on a rock surface (the interface faces
// are pieces of the rock's faces, so their vertices lie on it to rounding). Fills
// out.touch_offset, touch_rock.
void find_touched_rocks(const SurfaceQuery& rock_query, CementGeometry& out) {
  std::vector<std::vector<int>> touch(out.solids.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t s = 0; s < out.solids.size(); ++s) {
    const Mesh& m = out.solids[s];
    for (std::size_t v = 0; v < m.num_vertices(); ++v) {
      const auto c = rock_query.closest(&m.V[3 * v], 1e-7);
      if (c.body >= 0) touch[s].push_back(c.body);
    }
    std::sort(touch[s].begin(), touch[s].end());
    touch[s].erase(std::unique(touch[s].begin(), touch[s].end()), touch[s].end());
  }
  out.touch_offset.push_back(0);
  for (const auto& t : touch) {
    out.touch_rock.insert(out.touch_rock.end(), t.begin(), t.end());
    out.touch_offset.push_back(int(out.touch_rock.size()));
  }
}

}  // namespace

// The steps: 1 bonds between close rocks, 2 the void lattice, 3 the bonds' radius factor,
// 4 scheme 3's band and defects, 5 the clogs' factor, then the exact Booleans once (6) and
// the rocks each solid touches (7).
CementGeometry cement_geometry(const CementInput& in, const CementOptions& opt) {
  check_options(opt);
  const auto& rocks = in.rocks;
  const SampleCylinder& cyl = in.cylinder;
  if (rocks.empty()) throw InputError("the sample holds no rock: nothing to cement");
  if (opt.fill_voids) return cement::fill_geometry(in, opt);
  const bool clogs = opt.scheme != "bonds", band_scheme = opt.scheme == "clogs-defects";
  CementGeometry out;
  out.target_fraction = opt.cement_fraction;
  geom::WallTimer timer;

  const SurfaceQuery rock_query(rocks);
  std::vector<cement::Bond> bonds = cement::find_bonds(rocks, rock_query, opt);
  out.seconds_bonds = timer.seconds();
  timer.restart();

  std::mt19937_64 rng = cement::stream(opt.seed, 2);
  const SampleLattice L = sample_lattice(rock_query, cyl, opt, rng, out);
  std::vector<double> tau_b;
  const double s_b = size_bonds(bonds, L, opt, clogs, tau_b);
  out.bond_scale = s_b;
  Band band;
  if (band_scheme) {
    band = place_band(bonds, s_b, cyl, opt, out);
    tau_b = bond_gauges(bonds, L, opt.bond_segments, true);
  }
  std::vector<char> covered(L.nv, 0);
  std::size_t n_cov = 0;
  for (std::size_t i = 0; i < L.nv; ++i)
    if (tau_b[i] < s_b) covered[i] = 1, ++n_cov;
  out.bond_fraction = double(n_cov) / double(L.N);
  std::optional<ClogSizing> clog;
  if (clogs) {
    clog = size_clogs(L, covered, n_cov, band, cyl, opt, out);
    out.clog_scale = clog->s_c;
    out.estimated_fraction = double(n_cov + clog->need) / double(L.N);
  } else {
    out.estimated_fraction = double(n_cov) / double(L.N);
  }
  for (const auto& b : bonds) {
    out.bond_rocks.insert(out.bond_rocks.end(), {b.a, b.b});
    out.bond_gap.push_back(b.gap);
    out.bond_area.push_back(b.area);
    out.bond_radius.push_back(std::min(s_b * b.rho, b.cap));
    out.bond_axis.insert(out.bond_axis.end(), b.end_a.begin(), b.end_a.end());
    out.bond_axis.insert(out.bond_axis.end(), b.end_b.begin(), b.end_b.end());
    out.bond_kept.push_back(b.kept ? 1 : 0);
  }
  out.seconds_growth = timer.seconds();
  timer.restart();

  const Mesh united = united_primitives(bonds, clog ? &*clog : nullptr, band, cyl, opt, out);
  build_solids(united, in.subtract.empty() ? in.rocks : in.subtract, cyl, opt, out);
  find_touched_rocks(rock_query, out);
  out.seconds_booleans = timer.seconds();

  const std::array<double, 3> check_offset{cement::u01(rng), cement::u01(rng), cement::u01(rng)};
  out.lattice_fraction = lattice_volume(out.solids, cyl, opt.lattice_spacing, check_offset).fraction();
  return out;
}

}  // namespace geom
