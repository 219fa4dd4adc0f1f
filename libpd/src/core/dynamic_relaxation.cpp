// Adaptive dynamic relaxation (Kilic & Madenci 2010; docs/solver.md §5): Simulation::relax
// and the fictitious dynamics it iterates.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "format_number.hpp"
#include "geom/error.hpp"
#include "global_ordered_sum.hpp"
#include "parallel.hpp"
#include "pd/simulation.hpp"
#include "pd/stable_time_step.hpp"
#include "simulation_records.hpp"

namespace pd {

namespace {

using detail::num;

// @throws geom::InputError for bad options or a loading time that is not finite
void check_relaxation(double time, const RelaxationOptions& o) {
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
    throw geom::InputError("relaxation: tolerance " + num(o.tolerance) + " must be positive (default 1e-4)");
  if (!(o.safety_factor > 0 && o.safety_factor <= 1))
    throw geom::InputError("relaxation: safety factor " + num(o.safety_factor) + " must be in (0, 1] (default 0.7)");
  if (!std::isfinite(time)) throw geom::InputError("relaxation: the loading time must be finite");
}

// The fictitious dynamics of one relaxation: λ, the points it holds, and the residual force
// of this and of the last iteration.
struct FictitiousDynamics {
  std::vector<double> lambda;      // #N λ_i = k_i/(2 safety²), unit step
  std::vector<std::uint8_t> held;  // #N 1: prescribed, or without stiffness (λ = 0)
  std::vector<double> F, F_prev;   // #N×3 residual force density [N/m³]
};

// λ from the stable-step stiffness k_i of the bonds intact now and the external springs κ_i
// (#N each [N/m⁵]), and the points without any stiffness held.
FictitiousDynamics fictitious_dynamics(std::vector<double> k_bonds, std::span<const double> kappa_external,
                                       double safety_factor, Subdomain* subdomain) {
  const std::size_t N = k_bonds.size();
  FictitiousDynamics d;
  d.lambda = std::move(k_bonds);
  std::vector<double>& lambda = d.lambda;
  const double scale = 1.0 / (2.0 * safety_factor * safety_factor);
  for (std::size_t i = 0; i < N; ++i) lambda[i] = (lambda[i] + kappa_external[i]) * scale;
  // A ghost's row is its owner's: so are its λ and, each iteration, its residual force.
  if (subdomain) subdomain->update_ghosts(lambda.data(), sizeof(double), sizeof(double));
  d.held.assign(N, 0);
  for (std::size_t i = 0; i < N; ++i) d.held[i] = lambda[i] > 0 ? 0 : 1;
  d.F.resize(3 * N);
  d.F_prev.assign(3 * N, 0.0);
  return d;
}

// F = f_int + f_ext (#N×3 each [N/m³]), zero at the held points.
void residual_force(FictitiousDynamics& d, std::span<const double> f_internal, std::span<const double> f_external,
                    Subdomain* subdomain) {
  const std::size_t N = d.held.size();
  std::vector<double>& F = d.F;
  const std::vector<std::uint8_t>& held = d.held;
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) F[k] = held[i] ? 0.0 : f_internal[k] + f_external[k];
  if (subdomain) subdomain->update_ghosts(F.data(), 3 * sizeof(double), 3 * sizeof(double));
}

// The iteration's four sums (the residual's two, the Rayleigh quotient's two; only the first
// two in iteration 0), each in the global point order: the terms of each point first (where
// the point is owned), then their sums (global_ordered_sum.hpp).
// @param[in] volume #N V [m³]; f_internal, u, v #N×3 at this iteration
std::array<double, 4> relaxation_sums(const FictitiousDynamics& d, std::span<const double> volume,
                                      std::span<const double> f_internal, const double* u, const double* v,
                                      std::uint64_t n, Subdomain* subdomain) {
  const std::size_t N = d.held.size();
  const std::vector<double>& F = d.F;
  const std::vector<double>& F_prev = d.F_prev;
  const std::vector<double>& lambda = d.lambda;
  const std::vector<std::uint8_t>& held = d.held;
  auto term = [&](std::size_t i, int which) {
    const double V = volume[i];
    switch (which) {
      case 0:
        return V * V * (F[3 * i] * F[3 * i] + F[3 * i + 1] * F[3 * i + 1] + F[3 * i + 2] * F[3 * i + 2]);
      case 1: {
        if (held[i]) return 0.0;
        const double* f = &f_internal[3 * i];
        return V * V * (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
      }
      case 2: {
        double s = 0;
        for (std::size_t k = 3 * i; k < 3 * i + 3; ++k)
          if (v[k] != 0) s += u[k] * u[k] * (-(F[k] - F_prev[k]) / (lambda[i] * v[k]));
        return s;
      }
      default:
        return u[3 * i] * u[3 * i] + u[3 * i + 1] * u[3 * i + 1] + u[3 * i + 2] * u[3 * i + 2];
    }
  };
  std::array<double, 4> sums{0, 0, 0, 0};
  const int nsums = n > 0 ? 4 : 2;
  std::vector<double> terms(4 * N, 0.0);
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i)
    for (int w = 0; w < nsums; ++w) terms[4 * i + static_cast<std::size_t>(w)] = term(i, w);
  const std::array<detail::SumInput, 1> in{{{terms, 4}}};
  detail::global_ordered_sums(
      subdomain, in, [](const auto& x, std::size_t i, int w) { return x[0][4 * i + static_cast<std::size_t>(w)]; },
      std::span<double>(sums.data(), static_cast<std::size_t>(nsums)));
  return sums;
}

// Damping c from the local Rayleigh quotient (Kilic & Madenci 2010, eqs. 20–21): only the
// components that moved in the last iteration enter ¹K; none in iteration 0.
double damping(const std::array<double, 4>& sums, std::uint64_t n) {
  double c = 0;
  if (n > 0) {
    const double num_k = sums[2], den = sums[3];
    if (num_k > 0 && den > 0) c = std::min(1.9, 2.0 * std::sqrt(num_k / den));
  }
  return c;
}

}  // namespace

RelaxationResult Simulation::relax(double time, const RelaxationOptions& o) {
  check_relaxation(time, o);
  finalize_time_step();
  if (options_.mass_scaling.enabled)
    throw geom::InputError("relaxation: mass scaling is for the explicit integrator (dynamic relaxation "
                           "has a fictitious density of its own); leave it out with adr");
  if (step_control_.adaptive())
    throw geom::InputError("relaxation: the measured contact step bound leaves the contact out of the "
                           "fictitious density; use the estimate with dynamic relaxation");
  const std::size_t N = points_.size();
  double* u = state_.u.data();
  double* v = state_.v.data();
  // Fictitious density from the stable-step stiffness of the bonds intact now.
  FictitiousDynamics d =
      fictitious_dynamics(bond_stiffness_density(bonds_, stable_bulk_modulus_, horizon_, options_.influence),
                          step_control_.kappa_external(), o.safety_factor, subdomain_.get());
  // Prescribed points sit at their motion's displacement at `time`, at rest; points without
  // any stiffness (λ = 0) stay where they are.
  std::fill(state_.v.begin(), state_.v.end(), 0.0);
  for (const auto& m : motions_) {
    const auto d_m = m->displacement(time);
    for (std::uint32_t i : m->points()) {
      d.held[i] = 1;
      for (int c = 0; c < 3; ++c) u[3 * i + c] = d_m[c];
    }
  }
  state_.time = time;
  evaluate(time, 0.0, false, true);

  const std::vector<double>& F = d.F;
  const std::vector<double>& lambda = d.lambda;
  const std::vector<std::uint8_t>& held = d.held;
  RelaxationResult res;
  for (std::uint64_t n = 0;; ++n) {
    // Residual force density F (zero at held points) and the convergence measure.
    residual_force(d, f_internal_, f_external_, subdomain_.get());
    const std::array<double, 4> sums = relaxation_sums(d, points_.volume, f_internal_, u, v, n, subdomain_.get());
    const double r2 = sums[0], f2 = sums[1];
    res.residual = f2 > 0 ? std::sqrt(r2 / f2) : (r2 > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    if (res.residual <= o.tolerance) {
      res.converged = true;
      break;
    }
    if (n == o.max_iterations) break;
    {
      geom::PhaseTimer timer(times_.integration);
      const double c = damping(sums, n);
      const bool first = n == 0;
      records_->visit(options_, [&](auto& rec, auto&) {
        using Real = std::decay_t<decltype(rec[0].x[0])>;
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
        for (std::size_t i = 0; i < N; ++i) {
          if (held[i]) continue;
          for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) {
            v[k] = first ? F[k] / (2.0 * lambda[i]) : ((2.0 - c) * v[k] + 2.0 * F[k] / lambda[i]) / (2.0 + c);
            u[k] += v[k];
            rec[i].u[k - 3 * i] = static_cast<Real>(u[k]);
          }
        }
      });
      d.F.swap(d.F_prev);
      state_.step += 1;
      res.iterations += 1;
    }
    evaluate(time, 1.0, o.break_in_iterations && options_.damage, false);
  }
  update_acceleration();
  return res;
}

}  // namespace pd
