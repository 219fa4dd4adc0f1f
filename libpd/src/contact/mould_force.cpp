#include "pd/mould_force.hpp"

#include <cmath>

#include "parallel.hpp"
#include "pd/simulation.hpp"

namespace pd {

namespace {

std::vector<double> penalty(const Simulation& sim) {
  const SolverPoints& P = sim.points();
  std::vector<double> k(P.size(), 0.0);
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.surface[i]) k[i] = P.youngs_modulus[i] * P.spacing[i] * P.spacing[i] / P.radius[i];
  return k;
}

std::vector<double> masses(const Simulation& sim) {
  const SolverPoints& P = sim.points();
  std::vector<double> m(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) m[i] = P.density[i] * P.volume[i];
  return m;
}

}  // namespace

MouldForce::MouldForce(const Simulation& sim, const Mould& mould, const MouldContactOptions& opt)
    : contact_(mould, opt, penalty(sim), masses(sim)), y_(sim.points().x.size(), 0.0) {}

void MouldForce::add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) {
  const SolverPoints& P = sim.points();
  const std::vector<double>& u = sim.state().u;
  const std::size_t n3 = y_.size();
#pragma omp parallel for schedule(static) if (n3 >= 3 * detail::kParallelMinPoints)
  for (std::size_t k = 0; k < n3; ++k) y_[k] = P.x[k] + u[k];
  contact_.evaluate(y_, sim.state().v, P.radius, ev.dt);
  const auto F = contact_.force();
  for (std::uint32_t i : contact_.loaded_points())
    for (int d = 0; d < 3; ++d) f[3 * i + d] += F[3 * i + d] / P.volume[i];
}

void MouldForce::add_stiffness(const Simulation& sim, std::span<double> kappa) const {
  const SolverPoints& P = sim.points();
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.surface[i]) kappa[i] += 2 * P.youngs_modulus[i] * P.spacing[i] * P.spacing[i] / P.radius[i] / P.volume[i];
}

}  // namespace pd
