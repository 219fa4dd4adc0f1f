#include "pd/body_force.hpp"

#include <cmath>

#include "geom/error.hpp"
#include "parallel.hpp"
#include "pd/simulation.hpp"

namespace pd {

std::array<double, 3> BodyForceField::acceleration(const double y[3]) const {
  if (kind == Kind::gravity) return {0, 0, -magnitude};
  const double d[3] = {centre[0] - y[0], centre[1] - y[1], centre[2] - y[2]};
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (len == 0) return {0, 0, 0};
  return {magnitude * d[0] / len, magnitude * d[1] / len, magnitude * d[2] / len};
}

const char* to_string(BodyForceField::Kind k) { return k == BodyForceField::Kind::gravity ? "gravity" : "isotropic"; }

BodyForceField::Kind body_force_kind_from_string(const std::string& s) {
  if (s == "gravity") return BodyForceField::Kind::gravity;
  if (s == "isotropic") return BodyForceField::Kind::isotropic;
  throw geom::InputError("body force '" + s + "': expected gravity or isotropic");
}

BodyForce::BodyForce(const BodyForceField& field) : field_(field) {
  if (!(field.magnitude >= 0) || !std::isfinite(field.magnitude))
    throw geom::InputError("body force: magnitude " + std::to_string(field.magnitude) +
                           " m/s² must be finite and ≥ 0 (gravity: 9.81)");
}

void BodyForce::add_forces(const Simulation& sim, const ForceEvaluation&, std::span<double> f) {
  const SolverPoints& P = sim.points();
  const std::vector<double>& u = sim.state().u;
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) if (n >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < n; ++i) {
    const double y[3] = {P.x[3 * i] + u[3 * i], P.x[3 * i + 1] + u[3 * i + 1], P.x[3 * i + 2] + u[3 * i + 2]};
    const auto g = field_.acceleration(y);
    for (int d = 0; d < 3; ++d) f[3 * i + d] += P.density[i] * g[d];
  }
}

}  // namespace pd
