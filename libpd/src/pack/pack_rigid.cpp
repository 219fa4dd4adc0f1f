// Over 500 lines, run_rigid one 445-line function, kept so: split into named steps it gave h5diff-identical packings only with -ffp-contract=off (GCC then fuses the loop's multiply-adds differently), and every committed packing and the references built on them would change (measured, stop 33).
// The rigid-body packing model (docs/pack.md §2): every particle a rigid body whose surface
// points feel the touch-aware contact (contact.hpp) of the other particles and the mould's
// penalty contact (mould.hpp); velocity Verlet on the centroids and quaternions.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <array>
#include <iterator>
#include <utility>

#include "geom/error.hpp"
#include "pack_detail.hpp"
#include "parallel.hpp"
#include "pd/contact.hpp"
#include "geom/mesh.hpp"
#include "pd/cell_grid.hpp"
#include "pd/rigid_body.hpp"

namespace pd::detail {

namespace {

// Loops over the balls run on one thread below this size: a parallel region per step costs
// more than such a loop on a loaded machine (measured: 10 particles, 4,100 balls, 2 threads
// under a load of 6: 20× slower than 1 thread).
constexpr std::size_t kRigidParallelMin = 32768;

void cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

void mat_vec(const double* R, const double* a, double* out) {
  for (int r = 0; r < 3; ++r) out[r] = R[3 * r] * a[0] + R[3 * r + 1] * a[1] + R[3 * r + 2] * a[2];
}

void mat_t_vec(const double* R, const double* a, double* out) {
  for (int r = 0; r < 3; ++r) out[r] = R[r] * a[0] + R[3 + r] * a[1] + R[6 + r] * a[2];
}

// Vertices of a closed surface thinned to a spacing: kept greedily in vertex order when no
// kept vertex lies within `spacing` (found with the cell grid), with their
// area-weighted vertex normals. Deterministic.
struct SurfaceSamples {
  std::vector<double> p;  // #S×3 positions [m]
  std::vector<double> n;  // #S×3 outward unit normals
  double area = 0;        // of the surface [m²]
};

SurfaceSamples surface_samples(const geom::Mesh& mesh, double spacing) {
  const std::size_t V = mesh.num_vertices();
  std::vector<double> vn(3 * V, 0.0);
  SurfaceSamples out;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const int* t = &mesh.F[3 * f];
    const double* a = &mesh.V[3 * t[0]];
    const double* b = &mesh.V[3 * t[1]];
    const double* c = &mesh.V[3 * t[2]];
    const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double fn[3];
    cross(e1, e2, fn);  // |fn| = twice the face's area
    out.area += 0.5 * std::sqrt(fn[0] * fn[0] + fn[1] * fn[1] + fn[2] * fn[2]);
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) vn[3 * t[k] + d] += fn[d];
  }
  // The mesh's bounding box holds every vertex.
  std::array<double, 3> lo{}, hi{};
  for (int d = 0; d < 3; ++d) lo[d] = hi[d] = V ? mesh.V[d] : 0.0;
  for (std::size_t v = 0; v < V; ++v)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], mesh.V[3 * v + d]);
      hi[d] = std::max(hi[d], mesh.V[3 * v + d]);
    }
  CellGrid grid(lo, hi, spacing, V);
  const double s2 = spacing * spacing;
  for (std::size_t v = 0; v < V; ++v) {
    const double* x = &mesh.V[3 * v];
    const bool near = grid.any_around(x, [&](std::uint32_t u) {
      const double* y = &out.p[3 * u];
      const double dx = x[0] - y[0], dy = x[1] - y[1], dz = x[2] - y[2];
      return dx * dx + dy * dy + dz * dz < s2;
    });
    const double l = std::sqrt(vn[3 * v] * vn[3 * v] + vn[3 * v + 1] * vn[3 * v + 1] + vn[3 * v + 2] * vn[3 * v + 2]);
    if (near || !(l > 0)) continue;
    grid.insert(static_cast<std::uint32_t>(out.p.size() / 3), x);
    out.p.insert(out.p.end(), x, x + 3);
    for (int d = 0; d < 3; ++d) out.n.push_back(vn[3 * v + d] / l);
  }
  return out;
}

}  // namespace

PackEnd run_rigid(const PackStart& st, const PackOptions& opt) {
  const Model& m = *st.placed;
  const Points& P = m.points;
  const std::size_t B = m.bodies.size(), N = P.size();
  std::vector<std::vector<std::uint32_t>> points_of(B);
  for (std::size_t i = 0; i < N; ++i) points_of[P.body[i]].push_back(static_cast<std::uint32_t>(i));

  // Bodies: mass properties in the placed configuration; body frame = principal axes.
  RigidBodies rb;
  std::vector<double> q0(4 * B), c0(3 * B), density(B);
  double horizon = 0;
  for (std::size_t b = 0; b < B; ++b) {
    const Material& mat = m.materials[m.bodies.material[b]];
    density[b] = mat.density;
    horizon = std::max(horizon, mat.horizon);
    std::vector<double> x, V;
    for (std::uint32_t i : points_of[b]) {
      x.insert(x.end(), &P.x[3 * i], &P.x[3 * i] + 3);
      V.push_back(P.volume[i]);
    }
    const RigidBodyProperties props = rigid_body_properties(x, V, mat.density);
    const Quaternion q = quaternion_from_matrix(props.axes);
    rb.add(props.mass, props.inertia, props.centroid, q);
    std::copy(q.begin(), q.end(), &q0[4 * b]);
    std::copy(props.centroid.begin(), props.centroid.end(), &c0[3 * b]);
  }

  // Contact balls (docs/pack.md §4): the vertices of each particle's surface mesh, thinned
  // to a spacing of about h (the median surface-point spacing of the particles file, or
  // opt.ball_spacing), each the centre of a ball of radius r' = ball_radius × h tangent to
  // the surface from inside (centre v − r' n, n the area-weighted vertex normal). Balls on
  // the mesh cover its convex tips and edges, which the closest surface points of the
  // particle's own material points miss (a tip between them reached 1 mm into a neighbour);
  // one radius for all keeps the stiffness per ball (∝ 1/r) and the overlap uniform.
  double h_file = opt.ball_spacing;
  if (!(h_file > 0)) {
    std::vector<double> spacing;
    for (std::size_t i = 0; i < N; ++i)
      if (P.surface[i]) spacing.push_back(std::cbrt(P.volume[i]));
    std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
    h_file = spacing[spacing.size() / 2];
  }
  std::vector<SurfaceSamples> samples(B);
#pragma omp parallel for schedule(dynamic, 1)
  // Greedy thinning at a radius ρ leaves an area of about (1.3 ρ)² per kept vertex (measured on
  // the rockgen and NIST meshes), so ρ = 0.75 h gives balls about h apart.
  for (std::size_t b = 0; b < B; ++b) samples[b] = surface_samples(m.bodies.surface[b], 0.75 * h_file);
  std::vector<double> ball_spacing(B);
  for (std::size_t b = 0; b < B; ++b)
    ball_spacing[b] = std::sqrt(samples[b].area / static_cast<double>(samples[b].n.size() / 3));
  std::vector<double> sorted_spacing(ball_spacing);
  std::nth_element(sorted_spacing.begin(), sorted_spacing.begin() + B / 2, sorted_spacing.end());
  // h_s: the spacing the balls have (coarser than h_file where the mesh is coarser).
  const double h_s = sorted_spacing[B / 2];
  const double r_ball = opt.ball_radius * h_s;
  // Between the tangent points the envelope of the balls dips below a flat surface by
  // a²/(2r') at a distance a from the nearest ball centre; over a cell of area h² the mean of
  // a² is h²/6, so the mean dip is h²/(12 r'). Moving the balls out by it puts the envelope on
  // the surface on average instead of inside it: two surfaces then meet where the mesh says
  // (measured on the NIST packing: the largest penetration falls from 5.3 % to ~3 % of d̄).
  const double envelope_offset = h_s * h_s / (12 * r_ball);
  std::vector<std::size_t> first(B + 1, 0);
  for (std::size_t b = 0; b < B; ++b) first[b + 1] = first[b] + samples[b].n.size() / 3;
  const std::size_t C = first[B];
  std::vector<double> pb(3 * C), nb(3 * C), x0(3 * C), n0(3 * C), radius(C, r_ball), volume(C), cmass(C), bulk(C, 1.0);
  std::vector<int> cbody(C);
  std::vector<std::uint8_t> csurf(C, 1);
  for (std::size_t b = 0; b < B; ++b)
    for (std::size_t c = first[b]; c < first[b + 1]; ++c) {
      const std::size_t u = c - first[b];
      for (int d = 0; d < 3; ++d) {
        n0[3 * c + d] = samples[b].n[3 * u + d];
        x0[3 * c + d] = samples[b].p[3 * u + d] - (r_ball - envelope_offset) * n0[3 * c + d];
      }
      // A ball stands for its share of the surface, a patch h_b × h_b one h_b deep (the
      // volume a surface material point of that spacing has).
      volume[c] = ball_spacing[b] * ball_spacing[b] * ball_spacing[b];
      cbody[c] = static_cast<int>(b);
    }
  samples.clear();
  // The surface material point each ball hands its contact force to (the nearest one of its
  // body, in the placed configuration), for /packing/contact_force.
  std::vector<std::uint32_t> model_index(C);
  {
    std::vector<std::vector<std::uint32_t>> surface_of(B);
    for (std::size_t b = 0; b < B; ++b)
      for (std::uint32_t i : points_of[b])
        if (P.surface[i]) surface_of[b].push_back(i);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t c = 0; c < C; ++c) {
      double best = std::numeric_limits<double>::infinity();
      for (std::uint32_t i : surface_of[cbody[c]]) {
        const double dx = P.x[3 * i] - x0[3 * c], dy = P.x[3 * i + 1] - x0[3 * c + 1], dz = P.x[3 * i + 2] - x0[3 * c + 2];
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < best) best = d2, model_index[c] = i;
      }
    }
  }
  for (std::size_t c = 0; c < C; ++c) {
    const int b = cbody[c];
    const auto R0 = rotation_matrix({q0[4 * b], q0[4 * b + 1], q0[4 * b + 2], q0[4 * b + 3]});
    const double rel[3] = {x0[3 * c] - c0[3 * b], x0[3 * c + 1] - c0[3 * b + 1], x0[3 * c + 2] - c0[3 * b + 2]};
    mat_t_vec(R0.data(), rel, &pb[3 * c]);
    mat_t_vec(R0.data(), &n0[3 * c], &nb[3 * c]);
    // The contact's dashpot works on the masses of the two points in touch: a rigid body's
    // contact point carries the whole body (docs/pack.md §4), so each point "weighs" M.
    cmass[c] = rb.mass[b] / volume[c];
  }
  std::vector<double> y(x0), v(3 * C, 0.0);
  auto points = [&]() {
    return ContactPoints{x0, y, v, radius, volume, cmass, bulk, cbody, csurf};
  };

  ContactOptions copt = opt.contact;
  // r_c must exceed the touch distance 2r'; 2.2 r' keeps the contact neighbourhoods small
  // (cost ∝ r_c⁴) while the balls themselves, r' ≥ h, already cover the surface smoothly.
  copt.contact_radius = opt.contact.contact_radius > 0 ? opt.contact.contact_radius : 2.2 * r_ball;
  copt.repulsion = false;  // rigid: no broken bonds
  // Particles move as wholes, so the candidate lists stay good for longer: a skin of one
  // surface-point spacing cuts the searches against the contact's default of then (half the
  // median radius; an eighth now) for a few % more candidates (docs/pack.md §4).
  copt.skin = opt.contact.skin > 0 ? opt.contact.skin : h_s;
  const std::vector<BodyKind> kinds(B, BodyKind::rock);
  // Built once at a trial stiffness to find r_c, the families and the stiffness per point
  // (all linear in s), then at the stiffness used.
  constexpr double kTrialStiffness = 1e6;
  copt.stiffness = opt.contact.stiffness > 0 ? opt.contact.stiffness : kTrialStiffness;
  auto contact = std::make_unique<TouchAwareContact>(copt, horizon, ContactBodies{kinds, {}}, points());

  // Families H_i: the balls of the same body within min(δ, r_c), ascending, all intact. The
  // exact family reaches 2 r_c (a ball k shares L_i ∩ L_k with i up to there), but its outer
  // ring adds only terms of |y_k − y_j| near r_c and costs 4× the evaluation; the automatic
  // stiffness below is calibrated on the same families, so the packing does not see it
  // (docs/pack.md §4).
  const double fam_r = std::min(horizon, contact->contact_radius());
  std::vector<std::vector<std::uint32_t>> rows(C);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t c = 0; c < C; ++c) {
    const int b = cbody[c];
    for (std::size_t k = first[b]; k < first[b + 1]; ++k) {
      if (k == c) continue;
      const double dx = pb[3 * k] - pb[3 * c], dy = pb[3 * k + 1] - pb[3 * c + 1], dz = pb[3 * k + 2] - pb[3 * c + 2];
      if (dx * dx + dy * dy + dz * dz <= fam_r * fam_r) rows[c].push_back(static_cast<std::uint32_t>(k));
    }
  }
  std::vector<std::uint64_t> fam_offset(C + 1, 0);
  std::vector<std::uint32_t> fam_count(C), fam_neighbor;
  for (std::size_t c = 0; c < C; ++c) {
    fam_count[c] = static_cast<std::uint32_t>(rows[c].size());
    fam_offset[c + 1] = fam_offset[c] + rows[c].size();
  }
  fam_neighbor.reserve(fam_offset[C]);
  for (auto& r : rows) fam_neighbor.insert(fam_neighbor.end(), r.begin(), r.end());
  rows.clear();
  rows.shrink_to_fit();
  const ContactFamilies fam{fam_offset, fam_count, fam_neighbor, {}, {}, {}, {}};

  // Stiffness k_n of each ball against a flat body of the same point density, at touch:
  // k_n = ½ c S R/d² with d = R = 2r' (contact.hpp), S = Σ_k V_k Σ_j V_j/|y_k − y_j| over the
  // family balls k and the balls j of the other body within r_c of i and of k; the other body
  // is i's own patch flattened into the tangent plane and mirrored 2r' away (tangential
  // offsets kept). Curvature is left out: it only removes terms (convex) or adds a few
  // (concave), and the contact's own estimate, which mirrors the curved patch, puts a
  // concave patch's balls next to their own images (outliers of 1000× the median).
  std::vector<double> k_n(C, 0.0);
  {
    const double rc2 = contact->contact_radius() * contact->contact_radius();
    const double gap2 = 4 * r_ball * r_ball;
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t c = 0; c < C; ++c) {
      const double* n = &nb[3 * c];
      std::vector<double> t;  // tangential offsets (2 coordinates via a basis), volume
      double e1[3], e2[3];
      const double a[3] = {std::abs(n[0]) < 0.9 ? 1.0 : 0.0, std::abs(n[0]) < 0.9 ? 0.0 : 1.0, 0.0};
      cross(n, a, e1);
      const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      for (double& q : e1) q /= l1;
      cross(n, e1, e2);
      auto push = [&](std::size_t k) {
        const double r[3] = {pb[3 * k] - pb[3 * c], pb[3 * k + 1] - pb[3 * c + 1], pb[3 * k + 2] - pb[3 * c + 2]};
        t.insert(t.end(), {r[0] * e1[0] + r[1] * e1[1] + r[2] * e1[2], r[0] * e2[0] + r[1] * e2[1] + r[2] * e2[2], volume[k]});
      };
      push(c);
      for (std::uint64_t e = fam_offset[c]; e < fam_offset[c + 1]; ++e) push(fam_neighbor[e]);
      double S = 0;
      for (std::size_t j = 0; j < t.size(); j += 3) {
        if (t[j] * t[j] + t[j + 1] * t[j + 1] + gap2 >= rc2) continue;  // j ∉ L_i
        for (std::size_t k = 0; k < t.size(); k += 3) {
          const double d2 = (t[j] - t[k]) * (t[j] - t[k]) + (t[j + 1] - t[k + 1]) * (t[j + 1] - t[k + 1]) + gap2;
          if (d2 < rc2) S += t[k + 2] * t[j + 2] / std::sqrt(d2);
        }
      }
      k_n[c] = contact->c() * S / (4 * r_ball);
    }
  }
  std::vector<double> sorted(k_n);
  std::nth_element(sorted.begin(), sorted.begin() + C / 2, sorted.end());
  const double kn_median = sorted[C / 2];
  double stiffness = copt.stiffness;
  if (!(opt.contact.stiffness > 0)) {
    // Automatic s: one ball of median stiffness carrying the weight of a mean particle
    // overlaps by overlap_ratio × r' (docs/pack.md §4).
    double mass_sum = 0;
    for (double M : rb.mass) mass_sum += M;
    const double k_target = mass_sum / static_cast<double>(B) * st.field.magnitude / (opt.overlap_ratio * r_ball);
    stiffness = kTrialStiffness * k_target / kn_median;
    for (double& k : k_n) k *= stiffness / kTrialStiffness;
    copt.stiffness = stiffness;
    contact = std::make_unique<TouchAwareContact>(copt, horizon, ContactBodies{kinds, {}}, points());
  }
  // A few balls (tiny tet volumes, concave spots) get outlying estimates; the mould takes the
  // stiffness clamped to the 1st..99th percentile, and so does the stable step.
  std::vector<double> pct(k_n);
  std::sort(pct.begin(), pct.end());
  const double k_lo = pct[C / 100], k_hi = pct[std::min(C - 1, C - 1 - C / 100)];
  std::vector<double> k_wall(C), wall_mass(C);
  for (std::size_t c = 0; c < C; ++c) {
    k_wall[c] = std::clamp(k_n[c], k_lo, k_hi);
    wall_mass[c] = rb.mass[cbody[c]];
  }
  MouldContactOptions mopt;
  mopt.friction = opt.mould_friction >= 0 ? opt.mould_friction : opt.contact.friction;
  mopt.damping_ratio = opt.contact.damping_ratio;
  MouldContact mould(st.mould, mopt, k_wall, wall_mass);

  // Stable step (docs/pack.md §4): kContactBalls balls of the 99th-percentile stiffness
  // pressed at once, each touch held by two springs k_n (one per direction of the
  // touch-aware search), against the effective mass of both bodies at the ball,
  // 1/m* = 1/M + |r|²/I_min: ω² = 2 · 2 n k_n / m*, Δt = safety · 2/ω. (Measured on 10
  // NIST particles: stable and at rest in the same time up to 8× the step of a whole patch
  // of balls, the bound this replaces.)
  constexpr double kContactBalls = 4;
  double dt = opt.time_step;
  if (!(dt > 0)) {
    double w2_max = 0;
    for (std::size_t c = 0; c < C; ++c) {
      const int b = cbody[c];
      const double I_min = std::min({rb.inertia[3 * b], rb.inertia[3 * b + 1], rb.inertia[3 * b + 2]});
      const double r2 = pb[3 * c] * pb[3 * c] + pb[3 * c + 1] * pb[3 * c + 1] + pb[3 * c + 2] * pb[3 * c + 2];
      w2_max = std::max(w2_max, 2.0 * 2.0 * kContactBalls * k_hi * (1.0 / rb.mass[b] + r2 / I_min));
    }
    dt = opt.safety_factor * 2.0 / std::sqrt(w2_max);
  }
  // Bounding radius of each body's balls about its centroid (mould candidates).
  std::vector<double> bound(B, 0.0);
  for (std::size_t c = 0; c < C; ++c)
    bound[cbody[c]] = std::max(bound[cbody[c]], std::sqrt(pb[3 * c] * pb[3 * c] + pb[3 * c + 1] * pb[3 * c + 1] +
                                                          pb[3 * c + 2] * pb[3 * c + 2]) + r_ball);
  // Drag must stay well inside the explicit limit γΔt < 2.
  if (!(opt.drag * dt < 0.5))
    throw geom::InputError("pack: drag " + std::to_string(opt.drag) + " /s with a step of " + std::to_string(dt) +
                           " s (γΔt ≥ 0.5); lower --drag");

  std::vector<double> R(9 * B), w(3 * B), F(3 * B), T(3 * B), F_sum(3 * B, 0.0);
  std::size_t summed = 0;  // evaluations in F_sum
  double max_overlap = 0;  // largest ball overlap over the run, (R − d)/R
  std::vector<std::uint32_t> mould_candidates, watched;
  const double g = st.field.magnitude;
  // Positions and velocities of the balls: all of them (all = true), or only the watched ones
  // (the contact's and the mould's candidates of this search epoch; the others are not read).
  auto update_points = [&](bool all) {
    for (std::size_t b = 0; b < B; ++b) {
      const auto M = rotation_matrix({rb.q[4 * b], rb.q[4 * b + 1], rb.q[4 * b + 2], rb.q[4 * b + 3]});
      std::copy(M.begin(), M.end(), &R[9 * b]);
      const auto om = rb.angular_velocity(b);
      std::copy(om.begin(), om.end(), &w[3 * b]);
    }
    const std::size_t count = all ? C : watched.size();
#pragma omp parallel for schedule(static) if (count >= kRigidParallelMin)
    for (std::size_t u = 0; u < count; ++u) {
      const std::size_t c = all ? u : watched[u];
      const int b = cbody[c];
      double r[3], wr[3];
      mat_vec(&R[9 * b], &pb[3 * c], r);
      cross(&w[3 * b], r, wr);
      for (int d = 0; d < 3; ++d) {
        y[3 * c + d] = rb.x[3 * b + d] + r[d];
        v[3 * c + d] = rb.v[3 * b + d] + wr[d];
      }
    }
  };
  // A rigid ball's normal is its reference normal rotated with its body (NormalRequest's
  // neighbours are not needed).
  const NormalFunction normals = [&](const NormalRequest& req, std::span<double> out) {
    const auto pts = req.points;
    for (std::size_t u = 0; u < pts.size(); ++u) mat_vec(&R[9 * cbody[pts[u]]], &nb[3 * pts[u]], &out[3 * u]);
  };
  // Net force and torque of every body at the current configuration; F_sum accumulates the
  // net force without the drag for the rest check.
  auto evaluate = [&](double h, ContactSearch when) {
    contact->evaluate(points(), fam, normals, h, when);
    mould.evaluate(y, v, radius, h, mould_candidates);
    max_overlap = std::max({max_overlap, contact->stats().max_overlap_ratio, mould.max_overlap() / r_ball});
    const auto Fc = contact->force();
    const auto Fm = mould.force();
    for (std::size_t b = 0; b < B; ++b) {
      const auto a = st.field.acceleration(&rb.x[3 * b]);
      for (int d = 0; d < 3; ++d) F[3 * b + d] = rb.mass[b] * a[d], T[3 * b + d] = 0;
    }
    auto add = [&](std::span<const std::uint32_t> loaded, std::span<const double> f) {
      for (std::uint32_t c : loaded) {
        const int b = cbody[c];
        double r[3], t[3];
        for (int d = 0; d < 3; ++d) r[d] = y[3 * c + d] - rb.x[3 * b + d];
        cross(r, &f[3 * c], t);
        for (int d = 0; d < 3; ++d) F[3 * b + d] += f[3 * c + d], T[3 * b + d] += t[d];
      }
    };
    add(contact->loaded_points(), Fc);
    add(mould.loaded_points(), Fm);
    for (std::size_t k = 0; k < 3 * B; ++k) F_sum[k] += F[k];
    ++summed;
    for (std::size_t b = 0; b < B; ++b)
      for (int d = 0; d < 3; ++d) {
        F[3 * b + d] -= opt.drag * rb.mass[b] * rb.v[3 * b + d];
        T[3 * b + d] -= opt.drag * rb.L[3 * b + d];
      }
  };
  auto check = [&]() {
    RestCheck r;
    r.kinetic_ratio = rb.kinetic_energy() / st.reference_energy;
    double sum = 0;
    for (std::size_t b = 0; b < B; ++b) {
      // The mean over the steps since the last check: the contact forces of a packing at rest
      // still ring at the contact period (~1 ms, a few steps), which the mean filters out.
      const double* Fs = &F_sum[3 * b];
      const double f = std::sqrt(Fs[0] * Fs[0] + Fs[1] * Fs[1] + Fs[2] * Fs[2]) / static_cast<double>(summed);
      sum += g > 0 ? f / (rb.mass[b] * g) : 0.0;
    }
    r.unbalanced = sum / static_cast<double>(B);
    std::fill(F_sum.begin(), F_sum.end(), 0.0);
    summed = 0;
    return r;
  };

  PackEnd end;
  end.contact_stiffness = stiffness;
  PackReport& rep = end.report;
  // Search epochs. The contact's candidate lists hold while no ball has moved more than the
  // skin since the search; a rigid body's balls have moved at most |Δx| + 2 ρ sin(θ/2) (θ its
  // rotation since then, ρ its bounding radius), so the epoch lasts while that bound stays
  // below the skin for every body, and in it only the watched balls are moved and read. The
  // bound ends an epoch no later than the contact's own test would: the forces are the same.
  // Adaptive skin (opt.contact.skin = 0): the forces do not depend on the skin either (set_skin), only
  // the cost does. A skin of about kSkinSteps steps of the fastest ball's motion keeps the
  // searches that far apart while the evaluations walk the fewest candidates: during the fall
  // that is the default h, at rest h/8 (the candidate lists of a ball shrink ~2.5×).
  constexpr double kSkinSteps = 25;
  const double skin_max = copt.skin, skin_min = opt.contact.skin > 0 ? copt.skin : 0.125 * copt.skin;
  double skin = skin_max;
  std::vector<double> x_epoch(3 * B), q_epoch(4 * B);
  auto epoch_over = [&] {
    for (std::size_t b = 0; b < B; ++b) {
      const double* x = &rb.x[3 * b];
      const double* x0 = &x_epoch[3 * b];
      const Quaternion dq = quaternion_multiply({rb.q[4 * b], rb.q[4 * b + 1], rb.q[4 * b + 2], rb.q[4 * b + 3]},
                                                quaternion_conjugate({q_epoch[4 * b], q_epoch[4 * b + 1],
                                                                      q_epoch[4 * b + 2], q_epoch[4 * b + 3]}));
      const double dx = std::sqrt((x[0] - x0[0]) * (x[0] - x0[0]) + (x[1] - x0[1]) * (x[1] - x0[1]) +
                                  (x[2] - x0[2]) * (x[2] - x0[2]));
      const double half_sin = std::sqrt(dq[1] * dq[1] + dq[2] * dq[2] + dq[3] * dq[3]);  // |sin(θ/2)|
      // (1e-9 relative: rounding of the bound must not let a ball past the skin.)
      if ((dx + 2 * bound[b] * half_sin) * (1 + 1e-9) >= skin) return true;
    }
    return false;
  };
  // A new epoch: all balls moved, a new skin, the contact searches, the mould's candidates are
  // the balls within one skin of the wall or the floor, and the watched balls are theirs and the
  // contact's.
  auto start_epoch = [&](double h) {
    update_points(true);
    if (skin_max > skin_min) {
      double v_max = 0;
      for (std::size_t b = 0; b < B; ++b) {
        const double* vb = &rb.v[3 * b];
        const double* wb = &w[3 * b];
        v_max = std::max(v_max, std::sqrt(vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]) +
                                    std::sqrt(wb[0] * wb[0] + wb[1] * wb[1] + wb[2] * wb[2]) * bound[b]);
      }
      skin = std::clamp(kSkinSteps * v_max * dt, skin_min, skin_max);
      contact->set_skin(skin);
    }
    mould_candidates.clear();
    const double R_m = 0.5 * st.mould.diameter, reach = skin * (1 + 1e-9);
    for (std::size_t c = 0; c < C; ++c) {
      const double* yc = &y[3 * c];
      const double rho = std::sqrt(yc[0] * yc[0] + yc[1] * yc[1]);
      if (rho + radius[c] - R_m > -reach || st.mould.floor_z + radius[c] - yc[2] > -reach)
        mould_candidates.push_back(static_cast<std::uint32_t>(c));
    }
    std::copy(rb.x.begin(), rb.x.end(), x_epoch.begin());
    std::copy(rb.q.begin(), rb.q.end(), q_epoch.begin());
    evaluate(h, ContactSearch::now);
    const auto cw = contact->watched_points();
    watched.clear();
    std::set_union(cw.begin(), cw.end(), mould_candidates.begin(), mould_candidates.end(), std::back_inserter(watched));
  };
  start_epoch(0.0);
  auto step = [&] {
    rb.kick(F, T, 0.5 * dt);
    rb.drift(dt);
    if (epoch_over()) {
      start_epoch(dt);
    } else {
      update_points(false);
      evaluate(dt, ContactSearch::skip);
    }
    rb.kick(F, T, 0.5 * dt);
  };
  run_to_rest(dt, opt, st.reference_energy, step, check, end);
  end.searches = contact->stats().searches;
  rep.max_ball_overlap = max_overlap;
  rep.contact_points = C;
  rep.ball_radius = r_ball;

  // Final positions of all points, the rigid motion of every body, forces per point.
  end.y.assign(3 * N, 0.0);
  end.rotation.resize(4 * B);
  end.centroid = rb.x;
  end.placed_centroid = c0;
  for (std::size_t b = 0; b < B; ++b) {
    const Quaternion qb{rb.q[4 * b], rb.q[4 * b + 1], rb.q[4 * b + 2], rb.q[4 * b + 3]};
    const Quaternion q0b{q0[4 * b], q0[4 * b + 1], q0[4 * b + 2], q0[4 * b + 3]};
    const Quaternion dq = quaternion_multiply(qb, quaternion_conjugate(q0b));
    std::copy(dq.begin(), dq.end(), &end.rotation[4 * b]);
    const auto M = rotation_matrix(dq);
    for (std::uint32_t i : points_of[b]) {
      double rel[3] = {P.x[3 * i] - c0[3 * b], P.x[3 * i + 1] - c0[3 * b + 1], P.x[3 * i + 2] - c0[3 * b + 2]}, r[3];
      mat_vec(M.data(), rel, r);
      for (int d = 0; d < 3; ++d) end.y[3 * i + d] = rb.x[3 * b + d] + r[d];
    }
  }
  end.contact_force.assign(3 * N, 0.0);
  for (std::size_t c = 0; c < C; ++c)
    for (int d = 0; d < 3; ++d)
      end.contact_force[3 * model_index[c] + d] = contact->force()[3 * c + d] + mould.force()[3 * c + d];
  std::set<std::pair<int, int>> pairs;
  for (const DirectContact& dc : contact->contacts()) {
    if (!(dc.normal_force > 0)) continue;
    const int a = cbody[dc.point], b = dc.body;
    pairs.insert({std::min(a, b), std::max(a, b)});
  }
  end.coordination_number = 2.0 * static_cast<double>(pairs.size()) / static_cast<double>(B);
  return end;
}

}  // namespace pd::detail
