// The measured bond step bound (SolverOptions::bond_step_bound, docs/solver.md §5): ω_max² of
// the bonds' linear stiffness, M⁻¹K, by Lanczos over force evaluations.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "format_number.hpp"
#include "geom/error.hpp"
#include "geom/splitmix64.hpp"
#include "global_ordered_sum.hpp"
#include "pd/lanczos.hpp"
#include "pd/simulation.hpp"

namespace pd {

using detail::num;

double Simulation::bond_frequency_squared(std::span<const double> kappa) {
  const SolverPoints& P = points_;
  const std::size_t N = P.size();
  Subdomain* sub = subdomain_.get();
  // The probe's displacements: the largest 1e-3 of the finest spacing, so the bonds stay in
  // their linear range (|ξ + η| − |ξ| is linear to 1e-3 relative) and far above the float
  // records' rounding (the result holds to 6 digits from 1e-5 to 1e-2 h).
  double h_min = std::numeric_limits<double>::infinity();
  for (double h : P.spacing) h_min = std::min(h_min, h);
  if (sub) h_min = sub->min(h_min);
  const double amplitude = 1e-3 * h_min;
  const std::vector<double> u_saved = state_.u;
  if (sub) gather_constants();  // ρ and V on rank 0, as the energies use them
  // ⟨a, b⟩ = Σ_i ρ_i V_i a_i·b_i over the owned points in global order: M⁻¹K is self-adjoint in it.
  auto dot = [&](std::span<const double> a, std::span<const double> b) {
    const std::array<detail::SumInput, 4> in{
        {{P.density, 1, &gathered_density_}, {P.volume, 1, &gathered_volume_}, {a, 3}, {b, 3}}};
    return detail::global_ordered_sum(sub, in, [](const auto& x, std::size_t i) {
      return x[0][i] * x[1][i] *
             (x[2][3 * i] * x[3][3 * i] + x[2][3 * i + 1] * x[3][3 * i + 1] + x[2][3 * i + 2] * x[3][3 * i + 2]);
    });
  };
  // out = M⁻¹K q = −f(s q)/(s ρ): the bonds alone, none breaking, the ghosts as their owners.
  auto apply = [&](std::span<const double> q, std::span<double> out) {
    double q_max = 0;
    for (double x : q) q_max = std::max(q_max, std::abs(x));
    if (sub) q_max = sub->max(q_max);
    const double s = q_max > 0 ? amplitude / q_max : 1.0;
    for (std::size_t k = 0; k < 3 * N; ++k) state_.u[k] = s * q[k];
    pack_displacements();
    evaluate_bonds(false);
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t k = 3 * i; k < 3 * i + 3; ++k)
        out[k] = -f_internal_[k] / (s * P.density[i]) + (kappa.empty() ? 0.0 : 2.0 * kappa[i] / P.density[i] * q[k]);
    if (sub) sub->update_ghosts(out.data(), 3 * sizeof(double), 3 * sizeof(double));
  };
  // A pseudo-random start by global point index: the same on any thread or rank count.
  std::vector<double> start(3 * N);
  for (std::size_t i = 0; i < N; ++i) {
    const std::uint64_t g = sub ? sub->global_index()[i] : i;
    for (std::uint64_t c = 0; c < 3; ++c)
      start[3 * i + c] = static_cast<double>(geom::splitmix64(3 * g + c) >> 11) * 0x1p-53 - 0.5;
  }
  const bool residual_wanted = residual_wanted_;
  residual_wanted_ = false;
  const LanczosResult r = largest_eigenvalue(std::move(start), apply, dot);
  residual_wanted_ = residual_wanted;
  residual_current_ = false;
  state_.u = u_saved;
  forces_current_ = false;  // the next evaluation packs u back into the records
  // Not converged to the tolerance within the iterations: a spectrum crowded at its top, where
  // the Ritz value is then within the crowd (a chain's: 1e-4, pd/lanczos.hpp's test).
  if (!(r.eigenvalue > 0) || !std::isfinite(r.eigenvalue))
    throw geom::InputError("solver: the measured bond step bound found no positive stiffness (largest "
                           "eigenvalue " + num(r.eigenvalue) + " 1/s²); use --bond-step-bound estimate");
  return r.eigenvalue;
}

}  // namespace pd
