#include "pd/contact_force.hpp"

#include <algorithm>
#include <set>
#include <utility>

#include "parallel.hpp"
#include "pd/simulation.hpp"
#include "pd/touch_free_radii.hpp"
#include "pd/stable_time_step.hpp"

namespace pd {

namespace {

// Body pairs that hold at least one bond (rock–cement interfaces): only their point pairs can
// be bonded, so only they need the per-pair "bonded?" query.
std::vector<int> bonded_body_pairs(const Simulation& sim) {
  const Bonds& b = sim.bonds();
  const auto& body = sim.points().body;
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < b.points(); ++i)
    for (std::uint64_t e = b.offset[i]; e < b.offset[i + 1]; ++e) {
      const int bi = body[i], bj = body[b.neighbor[e]];
      if (bi < bj) pairs.insert({bi, bj});
    }
  std::vector<int> out;
  for (const auto& [a, c] : pairs) out.insert(out.end(), {a, c});
  return out;
}

std::vector<double> contact_radii(const Simulation& sim, const ContactOptions& opt) {
  const SolverPoints& P = sim.points();
  if (!opt.touch_free_reference) return P.radius;
  return touch_free_radii(P.x, P.radius, P.body, P.surface);
}

}  // namespace

ContactPoints ContactForce::reference_points(const Simulation& sim) const {
  const SolverPoints& P = sim.points();
  return {P.x, P.x, sim.state().v, radius_, P.volume, P.density, P.bulk_modulus, P.body, P.surface};
}

ContactForce::ContactForce(const Simulation& sim, const ContactOptions& opt, NormalMethod normals)
    : bond_pairs_(bonded_body_pairs(sim)),
      radius_(contact_radii(sim, opt)),
      model_(opt, sim.horizon(), ContactBodies{sim.body_kind(), bond_pairs_}, reference_points(sim)),
      normals_(normals) {
  y_.assign(sim.points().x.size(), 0.0);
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
  return {b.offset, b.intact_count, b.neighbor};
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
