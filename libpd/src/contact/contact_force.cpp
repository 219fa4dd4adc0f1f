#include "pd/contact_force.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <set>
#include <utility>

#include "geom/error.hpp"
#include "format_number.hpp"
#include "parallel.hpp"
#include "pd/simulation.hpp"
#include "pd/touch_free_radii.hpp"
#include "pd/stable_time_step.hpp"
#include "pd/subdomain.hpp"

namespace pd {

namespace {

// Body pairs that hold at least one bond (rock–cement interfaces): only their point pairs can
// be bonded, so only they need the per-pair "bonded?" query. Distributed: those of all ranks
// (the rows of a rank's ghosts are elsewhere).
std::vector<int> bonded_body_pairs(const Simulation& sim) {
  const Bonds& b = sim.bonds();
  const auto& body = sim.points().body;
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < b.points(); ++i)
    for (std::uint64_t e = b.offset[i]; e < b.offset[i + 1]; ++e) {
      const int bi = body[i], bj = body[b.neighbor[e]];
      if (bi < bj) pairs.insert({bi, bj});
    }
  if (Subdomain* sub = sim.subdomain()) {
    std::vector<double> mine;
    for (const auto& [a, c] : pairs) mine.insert(mine.end(), {static_cast<double>(a), static_cast<double>(c)});
    const std::vector<double> all = sub->all_gather(mine);
    for (std::size_t k = 0; k + 1 < all.size(); k += 2)
      pairs.insert({static_cast<int>(all[k]), static_cast<int>(all[k + 1])});
  }
  std::vector<int> out;
  for (const auto& [a, c] : pairs) out.insert(out.end(), {a, c});
  return out;
}

std::vector<double> contact_radii(const Simulation& sim, const ContactOptions& opt) {
  const SolverPoints& P = sim.points();
  if (!opt.touch_free_reference) return P.radius;
  std::vector<double> r = touch_free_radii(P.x, P.radius, P.body, P.surface);
  // An owned point's touching pairs are all here; a ghost's may not be: its owner's radius.
  if (Subdomain* sub = sim.subdomain()) sub->update_ghosts(r.data(), sizeof(double), sizeof(double));
  return r;
}

// Distributed: r_c and the skin of the whole model (medians over every rank's surface points),
// as the single process computes them, made explicit for every rank's contact.
ContactOptions whole_model_options(const Simulation& sim, ContactOptions opt, const std::vector<double>& radius) {
  Subdomain* sub = sim.subdomain();
  if (!sub) return opt;
  const SolverPoints& P = sim.points();
  const std::vector<double> surface_local(P.surface.begin(), P.surface.end());
  const std::vector<double> V = sub->gather_owned(P.volume, 1), r = sub->gather_owned(radius, 1),
                            surface_d = sub->gather_owned(surface_local, 1);
  double scales[2] = {0, 0};
  if (sub->rank() == 0) {
    const std::vector<std::uint8_t> surface(surface_d.begin(), surface_d.end());
    const ContactScales s = contact_scales(opt, V, r, surface);
    scales[0] = s.contact_radius;
    scales[1] = s.skin;
  }
  sub->broadcast(scales);
  opt.contact_radius = scales[0];
  opt.skin = scales[1];
  return opt;
}

// The contact's side of a distributed run, over the Simulation's Subdomain.
class SubdomainExchange final : public ContactExchange {
 public:
  explicit SubdomainExchange(const Simulation& sim) : sim_(sim), sub_(*sim.subdomain()) {}

  std::span<const std::uint8_t> owned() const override { return sub_.owned(); }
  bool any(bool mine) override { return sub_.any(mine); }

  void before_search(double reach) override {
    reach = sub_.max(reach);  // the largest r_max of all ranks
    const double margin = sub_.ghost_depth() - reach;
    // A point not here lay farther than the ghost depth D from every owned point at the
    // reference; it is within `reach` now only if two points moved by more than D − reach
    // relative to each other, which the extent of all displacements bounds.
    const std::vector<double>& u = sim_.state().u;
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (std::size_t k = 0; k < u.size(); ++k) {
      lo[k % 3] = std::min(lo[k % 3], u[k]);
      hi[k % 3] = std::max(hi[k % 3], u[k]);
    }
    double extent2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double e = sub_.max(hi[c]) + sub_.max(-lo[c]);
      extent2 += e * e;
    }
    if (std::sqrt(extent2) <= margin) return;
    // Some points moved farther (a fragment thrown off, say): look for a point within reach
    // of a rank's owned points that this rank does not hold.
    if (!covered(reach))
      throw geom::InputError("pdsolve under MPI: a point moved within the contact's reach of points whose rank "
                             "does not hold it (displacements up to " + detail::num(std::sqrt(extent2)) +
                             " m apart, the ghost layer's margin beyond the reach is " + detail::num(margin) +
                             " m); continue from the last checkpoint on one process (pdsolve --restart "
                             "CHECKPOINT, without mpirun)");
  }

  // Whether every point within `reach` of a rank's owned points is one of that rank's points
  // (collective). The owners of the points inside another rank's box (its owned points'
  // bounding box, grown by the reach) that that rank does not hold send them to all; each
  // rank measures those against its owned points.
  bool covered(double reach) {
    const SolverPoints& P = sim_.points();
    const std::vector<double>& u = sim_.state().u;
    const auto owned = sub_.owned();
    const auto gi = sub_.global_index();
    const std::size_t N = P.size();
    auto y = [&](std::size_t i, int c) { return P.x[3 * i + c] + u[3 * i + c]; };
    const double inf = std::numeric_limits<double>::infinity();
    double box[6] = {inf, inf, inf, -inf, -inf, -inf};
    for (std::size_t i = 0; i < N; ++i)
      if (owned[i])
        for (int c = 0; c < 3; ++c) box[c] = std::min(box[c], y(i, c)), box[3 + c] = std::max(box[3 + c], y(i, c));
    for (int c = 0; c < 3; ++c) box[c] -= reach, box[3 + c] += reach;
    const std::vector<double> boxes = sub_.all_gather(box);
    const std::size_t R = boxes.size() / 6;
    std::vector<int> peer_of(R, -1);
    for (std::size_t p = 0; p < sub_.peers(); ++p) peer_of[static_cast<std::size_t>(sub_.peer_rank(p))] = static_cast<int>(p);
    auto inside = [&](const double* b, const double* q) {
      return q[0] >= b[0] && q[1] >= b[1] && q[2] >= b[2] && q[0] <= b[3] && q[1] <= b[4] && q[2] <= b[5];
    };
    std::vector<double> suspects;  // global index, y
    for (std::size_t j = 0; j < N; ++j) {
      if (!owned[j]) continue;
      const double q[3] = {y(j, 0), y(j, 1), y(j, 2)};
      for (std::size_t r = 0; r < R; ++r) {
        if (static_cast<int>(r) == sub_.rank() || !inside(&boxes[6 * r], q)) continue;
        const int p = peer_of[r];
        const auto shared = p >= 0 ? sub_.shared_with(static_cast<std::size_t>(p)) : std::span<const std::uint32_t>{};
        if (std::binary_search(shared.begin(), shared.end(), static_cast<std::uint32_t>(j))) continue;
        suspects.insert(suspects.end(), {static_cast<double>(gi[j]), q[0], q[1], q[2]});
        break;
      }
    }
    const std::vector<double> all = sub_.all_gather(suspects);
    bool reached = false;
    for (std::size_t s = 0; s + 3 < all.size() && !reached; s += 4) {
      if (sub_.local_index(static_cast<std::uint32_t>(all[s])) >= 0 || !inside(box, &all[s + 1])) continue;
      for (std::size_t i = 0; i < N && !reached; ++i) {
        if (!owned[i]) continue;
        double d2 = 0;
        for (int c = 0; c < 3; ++c) d2 += (y(i, c) - all[s + 1 + c]) * (y(i, c) - all[s + 1 + c]);
        reached = d2 < reach * reach;
      }
    }
    return !sub_.any(reached);
  }

  std::vector<SharedContact> trade(std::span<const SharedContact> out) override {
    const auto gi = sub_.global_index();
    const auto owner = sub_.owner_peer();
    constexpr std::size_t kRow = 9;
    std::vector<std::vector<double>> msg(sub_.peers());
    for (const SharedContact& c : out) {
      std::vector<double>& m = msg[static_cast<std::size_t>(owner[c.partner])];
      m.insert(m.end(), {static_cast<double>(gi[c.point]), static_cast<double>(gi[c.partner]),
                         static_cast<double>(c.body), c.force[0], c.force[1], c.force[2], c.normal_force,
                         c.stiffness, 0.0});
    }
    std::vector<SharedContact> in;
    for (const std::vector<double>& m : sub_.exchange(msg))
      for (std::size_t r = 0; r + kRow <= m.size(); r += kRow) {
        const std::int64_t i = sub_.local_index(static_cast<std::uint32_t>(m[r]));
        const std::int64_t j = sub_.local_index(static_cast<std::uint32_t>(m[r + 1]));
        if (i < 0 || j < 0 || !sub_.owned()[static_cast<std::size_t>(j)])
          throw std::logic_error("contact: a neighbour sent a contact whose points are not both here");
        SharedContact c;
        c.point = static_cast<std::uint32_t>(i);
        c.partner = static_cast<std::uint32_t>(j);
        c.body = static_cast<int>(m[r + 2]);
        for (int q = 0; q < 3; ++q) c.force[q] = m[r + 3 + q];
        c.normal_force = m[r + 6];
        c.stiffness = m[r + 7];
        in.push_back(c);
      }
    return in;
  }

  void update_ghosts(std::span<double> per_point) override {
    sub_.update_ghosts(per_point.data(), sizeof(double), sizeof(double));
  }

 private:
  const Simulation& sim_;
  Subdomain& sub_;
};

}  // namespace

ContactPoints ContactForce::reference_points(const Simulation& sim) const {
  const SolverPoints& P = sim.points();
  return {P.x, P.x, sim.state().v, radius_, P.volume, P.density, P.bulk_modulus, P.body, P.surface};
}

ContactForce::ContactForce(const Simulation& sim, const ContactOptions& opt, NormalMethod normals)
    : bond_pairs_(bonded_body_pairs(sim)),
      radius_(contact_radii(sim, opt)),
      model_(whole_model_options(sim, opt, radius_), sim.horizon(), ContactBodies{sim.body_kind(), bond_pairs_},
             reference_points(sim)),
      normals_(normals) {
  y_.assign(sim.points().x.size(), 0.0);
  if (sim.subdomain()) {
    if (!sim.subdomain()->keeps_ghost_rows())
      throw std::logic_error("ContactForce: the subdomain's ghosts keep no rows (create it with the contact options)");
    model_.distribute(std::make_shared<SubdomainExchange>(sim));
  }
  if (opt.stiffness_cap > 0)
    model_.cap_stiffness(reference_points(sim), families(sim), sim.points().normal,
                         bond_stiffness_density(sim.bonds(), sim.points().bulk_modulus, sim.horizon(),
                                                sim.options().influence));
}

ContactPoints ContactForce::points(const Simulation& sim) const {
  const SolverPoints& P = sim.points();
  return {P.x, y_, sim.state().v, radius_, P.volume, P.density, P.bulk_modulus, P.body, P.surface};
}

ContactFamilies ContactForce::families(const Simulation& sim) const {
  const Bonds& b = sim.bonds();
  const Bonds& g = sim.ghost_rows();
  return {b.offset, b.intact_count, b.neighbor, g.offset, g.intact_count, g.neighbor, sim.exposed()};
}

void ContactForce::add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) {
  const SolverPoints& P = sim.points();
  const std::vector<double>& u = sim.state().u;
  const std::size_t n3 = y_.size();
#pragma omp parallel for schedule(static) if (n3 >= 3 * detail::kParallelMinPoints)
  for (std::size_t k = 0; k < n3; ++k) y_[k] = P.x[k] + u[k];
  const ContactFamilies fam = families(sim);
  const NormalFunction normals = [&](const NormalRequest& request, std::span<double> out) {
    current_normals(P.x, y_, P.volume, P.normal, normals_, request, out);
  };
  model_.evaluate(points(sim), fam, normals, ev.dt);
  const auto F = model_.force();
  for (std::uint32_t k : model_.loaded_points())
    for (int q = 0; q < 3; ++q) f[3 * k + q] += F[3 * k + q] / P.volume[k];
}

void ContactForce::add_stiffness(const Simulation& sim, std::span<double> kappa) const {
  model_.add_stiffness(reference_points(sim), families(sim), sim.points().normal, kappa);
}

bool ContactForce::bounds_step_when_engaged() const {
  return model_.options().step_bound == ContactStepBound::measured;
}

void ContactForce::add_engaged_stiffness(const Simulation& sim, std::span<double> kappa,
                                         std::vector<std::uint32_t>& points) const {
  model_.add_engaged_stiffness(sim.points().volume, kappa, points);
}

}  // namespace pd
