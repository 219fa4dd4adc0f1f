#include "pd/pack.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "geom/error.hpp"
#include "pack_detail.hpp"
#include "pd/bed_profile.hpp"
#include "pd/pack_fraction.hpp"
#include "pd/pack_overlap.hpp"
#include "pd/pack_placement.hpp"
#include "pd/rigid_body.hpp"
#include "format_number.hpp"

namespace pd {

namespace {

using geom::InputError;

using detail::num;

void check_options(const PackOptions& o) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (o.count < 1) throw InputError("pack: --count " + std::to_string(o.count) + " must be at least 1");
  if (!(o.mould_diameter > 0) || !finite(o.mould_diameter))
    throw InputError("pack: --mould-diameter " + num(o.mould_diameter) + " m must be positive (the paper: 0.05)");
  const ContactOptions& c = o.contact;
  if (!(c.friction >= 0) || !finite(c.friction))
    throw InputError("pack: --friction " + num(c.friction) + " must be ≥ 0 (the paper: 0.5)");
  if (!finite(o.mould_friction)) throw InputError("pack: --mould-friction must be finite (< 0: --friction)");
  if (!(o.gravity > 0) || !finite(o.gravity))
    throw InputError("pack: --gravity " + num(o.gravity) + " m/s² must be positive (9.81)");
  if (!(c.stiffness >= 0) || !finite(c.stiffness))
    throw InputError("pack: --contact-stiffness " + num(c.stiffness) + " N/m must be ≥ 0 (0 = default)");
  if (!(c.damping_ratio >= 0 && c.damping_ratio < 1))
    throw InputError("pack: --damping " + num(c.damping_ratio) + " must be in [0, 1) (the paper: 0.05)");
  if (!(c.contact_radius >= 0) || !finite(c.contact_radius) || !(c.skin >= 0) || !finite(c.skin))
    throw InputError("pack: contact radius and skin must be ≥ 0 (0 = automatic)");
  if (!(o.ball_radius > 0) || !finite(o.ball_radius))
    throw InputError("pack: ball radius factor " + num(o.ball_radius) + " must be positive");
  if (!(o.overlap_ratio > 0) || !finite(o.overlap_ratio))
    throw InputError("pack: overlap ratio " + num(o.overlap_ratio) + " must be positive");
  if (!(o.drag >= 0) || !finite(o.drag)) throw InputError("pack: --drag " + num(o.drag) + " /s must be ≥ 0");
  if (!(o.time_step >= 0) || !finite(o.time_step))
    throw InputError("pack: --time-step " + num(o.time_step) + " s must be ≥ 0 (0 = automatic)");
  if (!(o.safety_factor > 0 && o.safety_factor <= 1))
    throw InputError("pack: safety factor " + num(o.safety_factor) + " must be in (0, 1]");
  if (!(o.kinetic_tolerance > 0) || !(o.unbalanced_tolerance > 0) || !finite(o.kinetic_tolerance) ||
      !finite(o.unbalanced_tolerance))
    throw InputError("pack: the rest tolerances must be positive");
  if (!(o.max_time > 0) || !finite(o.max_time))
    throw InputError("pack: --max-time " + num(o.max_time) + " s must be positive");
  if (o.check_every < 1) throw InputError("pack: check interval " + std::to_string(o.check_every) + " must be ≥ 1");
  if (!(o.pd_modulus_scale > 0) || !finite(o.pd_modulus_scale))
    throw InputError("pack: --pd-modulus-scale " + num(o.pd_modulus_scale) + " must be positive");
  if (!(o.fraction_spacing >= 0) || !finite(o.fraction_spacing))
    throw InputError("pack: fraction spacing " + num(o.fraction_spacing) + " m must be ≥ 0");
}

// Volume centroid heights and volumes of the bodies of points y.
void body_centroids(const Points& P, std::span<const double> y, std::size_t B, std::vector<double>& c,
                    std::vector<double>& vol) {
  c.assign(3 * B, 0.0);
  vol.assign(B, 0.0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const int b = P.body[i];
    vol[b] += P.volume[i];
    for (int d = 0; d < 3; ++d) c[3 * b + d] += P.volume[i] * y[3 * i + d];
  }
  for (std::size_t b = 0; b < B; ++b)
    for (int d = 0; d < 3; ++d) c[3 * b + d] /= vol[b];
}

double top_of(const std::vector<geom::Mesh>& meshes) {
  double z = -std::numeric_limits<double>::infinity();
  for (const auto& m : meshes)
    for (std::size_t v = 2; v < m.V.size(); v += 3) z = std::max(z, m.V[v]);
  return z;
}

}  // namespace

const char* to_string(PackModel m) { return m == PackModel::rigid ? "rigid" : "pd"; }

PackModel pack_model_from_string(const std::string& s) {
  if (s == "rigid") return PackModel::rigid;
  if (s == "pd") return PackModel::pd;
  throw InputError("pack model '" + s + "': expected rigid or pd");
}

namespace {

// The start of a run: the placed particles, the mould, d̄ and E_ref = Σ M g d̄, and the body
// force (the isotropic field pulls towards the axis at the mid-height of the placed column).
detail::PackStart pack_start(const Model& placed, const Mould& mould, const PackOptions& opt) {
  const std::size_t B = placed.bodies.size();
  std::vector<double> c_placed, vol;
  body_centroids(placed.points, placed.points.x, B, c_placed, vol);
  detail::PackStart st;
  st.placed = &placed;
  st.mould = mould;
  double size_sum = 0, mg = 0;
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (std::size_t b = 0; b < B; ++b) {
    size_sum += std::cbrt(6 * vol[b] / std::numbers::pi);
    mg += placed.materials[placed.bodies.material[b]].density * vol[b] * opt.gravity;
    z_lo = std::min(z_lo, c_placed[3 * b + 2]);
    z_hi = std::max(z_hi, c_placed[3 * b + 2]);
  }
  st.mean_size = size_sum / static_cast<double>(B);
  st.reference_energy = mg * st.mean_size;
  st.field.kind = opt.body_force;
  st.field.magnitude = opt.gravity;
  st.field.centre = {0, 0, 0.5 * (z_lo + z_hi)};
  return st;
}

// The packing: the placed model with the final points, and its normals and surfaces turned
// with each body's (best-fit) rotation; info gets each body's transform from the particles
// file (rotation, translation).
Model packed_model(const Model& placed, const Placement& placement, const detail::PackEnd& end, PackingInfo& info) {
  const std::size_t B = placed.bodies.size();
  Model out = placed;
  out.info = FileInfo{};
  out.info.stage = Stage::packing;
  out.points.x = end.y;
  info.rotation.resize(4 * B);
  info.translation.resize(3 * B);
  std::vector<std::array<double, 9>> Rd(B);
  for (std::size_t b = 0; b < B; ++b) {
    const Quaternion dq{end.rotation[4 * b], end.rotation[4 * b + 1], end.rotation[4 * b + 2], end.rotation[4 * b + 3]};
    Rd[b] = rotation_matrix(dq);
    const double* cp = &end.placed_centroid[3 * b];
    const double* cf = &end.centroid[3 * b];
    auto& mesh = out.bodies.surface[b];
    for (std::size_t v = 0; v < mesh.V.size(); v += 3) {
      const double rel[3] = {mesh.V[v] - cp[0], mesh.V[v + 1] - cp[1], mesh.V[v + 2] - cp[2]};
      for (int r = 0; r < 3; ++r)
        mesh.V[v + r] = cf[r] + Rd[b][3 * r] * rel[0] + Rd[b][3 * r + 1] * rel[1] + Rd[b][3 * r + 2] * rel[2];
    }
    // File → packing: x' = R_out (c_src + s (x − c_src)) + t with R_out = R_Δ R_q and
    // t = c_final + R_Δ (c_k − c_placed) − R_out c_src (exact for s = 1).
    const Quaternion q{placement.rotation[4 * b], placement.rotation[4 * b + 1], placement.rotation[4 * b + 2],
                       placement.rotation[4 * b + 3]};
    const Quaternion q_out = quaternion_multiply(dq, q);
    std::copy(q_out.begin(), q_out.end(), &info.rotation[4 * b]);
    const auto Ro = rotation_matrix(q_out);
    const double* cs = &placement.source_centroid[3 * placement.source[b]];
    const double* ck = &placement.centroid[3 * b];
    for (int r = 0; r < 3; ++r) {
      double t = cf[r];
      for (int k = 0; k < 3; ++k) t += Rd[b][3 * r + k] * (ck[k] - cp[k]) - Ro[3 * r + k] * cs[k];
      info.translation[3 * b + r] = t;
    }
  }
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    const auto& M = Rd[out.points.body[i]];
    const double n[3] = {placed.points.normal[3 * i], placed.points.normal[3 * i + 1], placed.points.normal[3 * i + 2]};
    for (int r = 0; r < 3; ++r) out.points.normal[3 * i + r] = M[3 * r] * n[0] + M[3 * r + 1] * n[1] + M[3 * r + 2] * n[2];
  }
  return out;
}

// The report of a packing (docs/pack.md §5): the run's record, the bed's heights, fraction
// and profiles, and the largest penetrations.
void pack_report(const Model& placed, const Model& out, const detail::PackStart& st, const detail::PackEnd& end,
                 const FractionRegion& region, const RockFraction& fraction, const PackOptions& opt,
                 PackReport* report) {
  const PackingOverlap overlap = packing_overlap(out.bodies.surface, st.mould);
  *report = end.report;
  report->mean_size = st.mean_size;
  report->contact_stiffness = end.contact_stiffness;
  report->initial_height = top_of(placed.bodies.surface) - st.mould.floor_z;
  report->height = top_of(out.bodies.surface) - st.mould.floor_z;
  report->rock_fraction = fraction.fraction;
  report->region_radius = region.radius;
  report->region_bottom = region.bottom;
  report->region_top = region.top;
  report->coordination_number = end.coordination_number;
  // Where the bed is loose: the wall's layer (r within ~d̄/2 of the wall), the floor's and
  // the rough top (docs/pack.md §5).
  ProfileGrid grid;
  grid.radius = 0.5 * opt.mould_diameter;
  grid.bottom = st.mould.floor_z, grid.top = top_of(out.bodies.surface);
  grid.dr = grid.dz = 0.5 * st.mean_size;
  const BedProfile profile = bed_profile(out.bodies.surface, grid, st.mean_size / 20);
  const int iz0 = static_cast<int>(std::floor((region.bottom - grid.bottom) / grid.dz));
  const int iz1 = static_cast<int>(std::ceil((region.top - grid.bottom) / grid.dz));
  report->fraction_by_radius = profile.by_radius(iz0, iz1);
  report->fraction_by_height = profile.by_height();
  report->max_penetration = overlap.max_penetration / st.mean_size;
  report->max_mould_penetration = overlap.max_mould_penetration / st.mean_size;
  report->contact_searches = end.searches;
}

}  // namespace

Model pack(const Model& particles, const PackOptions& opt, PackReport* report) {
  check_options(opt);
  const std::size_t S = particles.bodies.size();
  if (S == 0) throw InputError("pack: the particles file holds no particles (no bodies); make some with mesh2points");
  for (std::size_t s = 0; s < S; ++s)
    if (particles.bodies.surface[s].F.empty())
      throw InputError("pack: particle '" + particles.bodies.name[s] +
                       "' has no surface mesh (/bodies/surface); pack needs it for the rock fraction");

  PlacementOptions popt;
  popt.count = opt.count;
  popt.mould = Mould{opt.mould_diameter, 0.0};
  popt.seed = opt.seed;
  popt.scale_min = opt.scale_min;
  popt.scale_max = opt.scale_max;
  const Placement placement = initial_placement(particles, popt);
  const Model placed = placed_model(particles, placement);
  const std::size_t B = placed.bodies.size();
  const detail::PackStart st = pack_start(placed, popt.mould, opt);

  PackOptions o = opt;
  if (o.contact.stiffness == 0 && opt.model == PackModel::pd) o.contact.stiffness = ContactOptions{}.stiffness;
  detail::PackEnd end = opt.model == PackModel::rigid ? detail::run_rigid(st, o) : detail::run_pd(st, o);

  PackingInfo info;
  Model out = packed_model(placed, placement, end, info);
  std::vector<double> c_final, vol;
  body_centroids(out.points, out.points.x, B, c_final, vol);
  std::vector<double> cz(B);
  for (std::size_t b = 0; b < B; ++b) cz[b] = c_final[3 * b + 2];
  const FractionRegion region = central_region(opt.mould_diameter, st.mean_size, cz);
  const double h_f = opt.fraction_spacing > 0 ? opt.fraction_spacing : st.mean_size / 40;
  const RockFraction fraction = rock_fraction(out.bodies.surface, region, h_f);

  info.model = to_string(opt.model);
  info.body_force = to_string(opt.body_force);
  info.body_force_magnitude = opt.gravity;
  info.mould_diameter = opt.mould_diameter;
  info.mould_floor_z = st.mould.floor_z;
  info.friction = opt.contact.friction;
  info.rock_fraction = fraction.fraction;
  info.coordination_number = end.coordination_number;
  info.seed = opt.seed;
  info.contact_force = std::move(end.contact_force);
  info.history = std::move(end.history);
  out.packing = std::move(info);

  if (report) pack_report(placed, out, st, end, region, fraction, opt, report);
  return out;
}

}  // namespace pd
