#include "pd/time_step_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "format_number.hpp"
#include "geom/error.hpp"
#include "pd/external_force.hpp"
#include "pd/lps_diagonal_stiffness.hpp"
#include "pd/simulation.hpp"
#include "pd/stable_time_step.hpp"

namespace pd {

using detail::num;

void TimeStepControl::fix(const Simulation& sim, std::span<const std::shared_ptr<ExternalForce>> forces,
                          std::span<const double> stable_bulk_modulus, const BondSpectrum& measure) {
  if (fixed_) return;
  const SolverOptions& opt = sim.options();
  Subdomain* subdomain = sim.subdomain();
  const std::size_t N = sim.points().size();
  // κ of the forces' static springs; measured, also as pair springs (measure's 2κ/ρ), where a
  // spring to ground enters at half its κ.
  std::vector<double> kappa(N, 0.0), pair_kappa, one;
  if (measure) pair_kappa.assign(N, 0.0), one.resize(N);
  for (const auto& f : forces) {
    if (!measure) {
      f->add_stiffness(sim, kappa);
      continue;
    }
    std::fill(one.begin(), one.end(), 0.0);
    f->add_stiffness(sim, one);
    const double share = f->springs_to_ground() ? 0.5 : 1.0;
    for (std::size_t i = 0; i < N; ++i) kappa[i] += one[i], pair_kappa[i] += share * one[i];
  }
  const std::vector<double> k_bonds =
      pd::bond_stiffness_density(sim.bonds(), stable_bulk_modulus, sim.horizon(), opt.influence);
  if (measure) {
    // Measured: the bonds' ω_max², and that of the bonds with the static springs on the
    // diagonal, 2κ/ρ for a pair spring (as the estimate takes every spring) and κ/ρ for one
    // to a prescribed body (a rigid platen). The engaged springs then bound the step as in
    // the estimate, or by their Weyl sum with it where that is larger (engaged_step_limit).
    const double omega2_bonds = measure({});
    double kappa_max = 0;
    for (double k : pair_kappa) kappa_max = std::max(kappa_max, k);
    if (subdomain) kappa_max = subdomain->max(kappa_max);
    omega2_static_ = kappa_max > 0 ? measure(pair_kappa) : omega2_bonds;
    stable_dt_bonds_ = 2.0 / std::sqrt(omega2_bonds);
    stable_dt_ = 2.0 / std::sqrt(omega2_static_);
  } else {
    stable_dt_ = pd::stable_time_step(sim.points().density, k_bonds, kappa);
    stable_dt_bonds_ = pd::stable_time_step(sim.points().density, k_bonds);
    // A ghost's estimate (no bonds) is above its owner's: the global minimum is the serial one.
    if (subdomain) {
      stable_dt_ = subdomain->min(stable_dt_);
      stable_dt_bonds_ = subdomain->min(stable_dt_bonds_);
    }
  }
  adaptive_ = false;
  if (opt.time_step == 0)
    for (const auto& f : forces) adaptive_ = adaptive_ || f->bounds_step_when_engaged();
  if (adaptive_) {
    k_static_.resize(N);
    for (std::size_t i = 0; i < N; ++i) k_static_[i] = k_bonds[i] + kappa[i];
    kappa_engaged_.assign(N, 0.0);
  }
  if (opt.mass_scaling.enabled) {
    // The static springs of each point: the engaged bound's k_static_ where there is one.
    std::vector<double> k_static;
    if (!adaptive_) {
      k_static.resize(N);
      for (std::size_t i = 0; i < N; ++i) k_static[i] = k_bonds[i] + kappa[i];
    }
    dt_ = scale_static_masses(sim, adaptive_ ? k_static_ : k_static);
  } else {
    dt_ = opt.time_step > 0 ? opt.time_step : opt.safety_factor * stable_dt_;
  }
  {
    // The LPS diagonal's limit 2 sqrt(ρ_i/λ_i) (lps_diagonal_stiffness.hpp): a step above it is
    // proven unstable, and the coupled modes of a small body are stiffer still (0.9 of it
    // diverged in tests/physics/test_lps_stability.cpp, 0.7 held), so the points stepped
    // above safety × their limit are counted, and with lps_step_limit the step is capped
    // there (adapt only lowers Δt).
    const SolverPoints& P = sim.points();
    std::vector<double> G(N);
    for (std::size_t i = 0; i < N; ++i)
      G[i] = P.bulk_modulus[i] > 0 ? P.shear_modulus[i] * (stable_bulk_modulus[i] / P.bulk_modulus[i]) : 0.0;
    const std::vector<double> lambda =
        pd::lps_diagonal_stiffness(P.x, P.volume, P.weighted_volume, stable_bulk_modulus, G, sim.bonds());
    std::vector<double> limit(N, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < N; ++i)
      if (lambda[i] > 0) limit[i] = 2.0 * std::sqrt(P.density[i] / lambda[i]);
    lps_limit_ = limit.empty() ? std::numeric_limits<double>::infinity() : *std::min_element(limit.begin(), limit.end());
    if (subdomain) lps_limit_ = subdomain->min(lps_limit_);
    // (A measured bound holds every mode: no point is stepped above it.)
    stiff_points_ = 0;
    if (!measure)
      for (double l : limit) stiff_points_ += opt.safety_factor * l < dt_;
    if (subdomain) stiff_points_ = subdomain->sum(stiff_points_);
    if (opt.lps_step_limit && opt.time_step == 0) dt_ = std::min(dt_, opt.safety_factor * lps_limit_);
  }
  kappa_external_ = std::move(kappa);
  if (!(dt_ > 0) || !std::isfinite(dt_))
    throw geom::InputError("solver: no finite stable time step (no point has bonds or "
                           "external stiffness); give the time step explicitly");
  dt_initial_ = dt_;
  fixed_ = true;
}

double TimeStepControl::scale_static_masses(const Simulation& sim, std::span<const double> k_static) {
  const SolverOptions& opt = sim.options();
  Subdomain* subdomain = sim.subdomain();
  const MassScaling& ms = opt.mass_scaling;
  const double safety = opt.safety_factor;
  const double target = ms.time_step > 0 ? ms.time_step : safety * stable_dt_bonds_;
  if (!(target > 0) || !std::isfinite(target))
    throw geom::InputError("mass scaling: no finite target step (no point has bonds); give the "
                           "mass-scaling time step explicitly");
  const SolverPoints& P = sim.points();
  mass_cap_ = ms.max_added_mass * sim.model_mass();
  // DESIGN §3.5 solved for ρ: a point that needs it (safety · sqrt(2ρ/k) < Δt) gets
  // s_m · sqrt(2ρ'/k) = Δt, s_m the scaled points' own safety factor.
  const double tau2 = (target / safety) * (target / safety);
  const double tau2_scaled = (target / scaled_safety(sim)) * (target / scaled_safety(sim));
  mass_added_ = 0;
  std::size_t scaled = 0;
  // (distributed: the owned points, then the mass added summed in the global point order on
  // rank 0, and the ghosts take their owners' inertia)
  const std::span<const std::uint8_t> owned = subdomain ? subdomain->owned() : std::span<const std::uint8_t>{};
  std::vector<double> added(subdomain ? P.size() : 0, 0.0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!owned.empty() && !owned[i]) continue;
    if (!(0.5 * k_static[i] * tau2 > inertia_[i])) continue;
    const double need = 0.5 * k_static[i] * tau2_scaled;
    const double dm = (need - inertia_[i]) * P.volume[i];
    if (subdomain)
      added[i] = dm;
    else
      mass_added_ += dm;
    inertia_[i] = need;
    ++scaled;
  }
  if (subdomain) {
    Subdomain& sub = *subdomain;
    const std::vector<double> all = sub.gather_owned(added, 1);
    for (double dm : all)
      if (dm != 0) mass_added_ += dm;
    sub.broadcast({&mass_added_, 1});
    scaled = static_cast<std::size_t>(sub.sum(scaled));
    sub.update_ghosts(inertia_.data(), sizeof(double), sizeof(double));
  }
  if (mass_added_ > mass_cap_)
    throw geom::InputError("mass scaling: a step of " + num(target) + " s needs " + std::to_string(scaled) +
                           " points " + num(100.0 * mass_added_ / sim.model_mass()) +
                           " % heavier in all (the cap is " + num(100.0 * ms.max_added_mass) +
                           " %); give a smaller target or a higher cap" +
                           (adaptive_ ? std::string()
                                         : std::string(" (a contact's static estimate takes every surface point "
                                                       "as pressed: the measured contact step bound scales only "
                                                       "the points in touch)")));
  return target;
}

double TimeStepControl::springs_bound(double springs_only) const {
  // sqrt(2ρ/κ) = 2/sqrt(2κ/ρ): the engaged springs' ω² is 4/springs_only², which adds to the
  // measured one at most (Weyl's inequality).
  if (!std::isfinite(springs_only)) return 2.0 / std::sqrt(omega2_static_);
  return 2.0 / std::sqrt(omega2_static_ + 4.0 / (springs_only * springs_only));
}

double TimeStepControl::scaled_safety(const Simulation& sim) const {
  return std::min(sim.options().safety_factor, sim.options().mass_scaling.safety_factor);
}

double TimeStepControl::engaged_step_limit(const Simulation& sim, std::span<const std::shared_ptr<ExternalForce>> forces,
                                           SolverState& state, bool scale) {
  Subdomain* subdomain = sim.subdomain();
  engaged_points_.clear();
  for (const auto& f : forces)
    if (f->bounds_step_when_engaged()) f->add_engaged_stiffness(sim, kappa_engaged_, engaged_points_);
  const double tau = dt_ / sim.options().safety_factor;
  const double tau_scaled = dt_ / scaled_safety(sim);
  // min is exact in any order; the engaged κ goes back to zero for the next step.
  double limit = std::numeric_limits<double>::infinity();
  // A ghost's κ holds only the contacts known here: its owner bounds it.
  const std::span<const std::uint8_t> owned = subdomain ? subdomain->owned() : std::span<const std::uint8_t>{};
  std::vector<double> heavier;  // points that need more inertia: (index, ρ' needed, mass added, bound)
  // Measured bonds: also Weyl's bound of the measured ω² and the engaged springs alone.
  double weyl = std::numeric_limits<double>::infinity();
  for (std::uint32_t i : engaged_points_) {
    const double k = k_static_[i] + kappa_engaged_[i];
    if (omega2_static_ > 0 && kappa_engaged_[i] > 0 && (owned.empty() || owned[i]))
      weyl = std::min(weyl, springs_bound(std::sqrt(2.0 * inertia_[i] / kappa_engaged_[i])));
    kappa_engaged_[i] = 0;
    if (!(k > 0) || (!owned.empty() && !owned[i])) continue;
    const double bound = std::sqrt(2.0 * inertia_[i] / k);
    if (!scale) {
      limit = std::min(limit, bound);
      continue;
    }
    // ½kτ² ≤ ρ': the point steps stably at Δt. Only the points the cap keeps light bound it.
    if (!(0.5 * k * tau * tau > inertia_[i])) continue;
    const double need = 0.5 * k * tau_scaled * tau_scaled;
    const double index = subdomain ? subdomain->global_index()[i] : i;
    heavier.insert(heavier.end(), {index, need, (need - inertia_[i]) * sim.points().volume[i], bound});
  }
  if (scale) limit = std::min(limit, spend_mass_cap(sim, state, heavier));
  if (subdomain) limit = subdomain->min(limit);
  if (omega2_static_ > 0) {
    // The larger of the two bounds: the per-point estimate with the engaged springs (the
    // default's rule, the bonds' PD estimate in k_static_) or Weyl's, which holds rigorously.
    // Never below the estimate's own contact bound, and where the bonds' estimate is too bold
    // (a body below the resolution), the measured static step caps the run anyway (fix).
    if (subdomain) weyl = subdomain->min(weyl);
    limit = std::max(limit, weyl);
  }
  return limit;
}

double TimeStepControl::spend_mass_cap(const Simulation& sim, SolverState& state, std::vector<double> heavier) {
  Subdomain* subdomain = sim.subdomain();
  constexpr std::size_t kRow = 4;
  // The cap is spent in ascending point order (global under MPI: every rank sees every
  // candidate and replays the same decisions), whatever the thread or rank count.
  if (subdomain) heavier = subdomain->all_gather(heavier);
  std::vector<std::size_t> order(heavier.size() / kRow);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return heavier[kRow * a] < heavier[kRow * b]; });
  double limit = std::numeric_limits<double>::infinity();
  for (std::size_t r : order) {
    const double* row = &heavier[kRow * r];
    if (!(mass_added_ + row[2] <= mass_cap_)) {
      limit = std::min(limit, row[3]);
      continue;
    }
    mass_added_ += row[2];
    const std::int64_t i = subdomain ? subdomain->local_index(static_cast<std::uint32_t>(row[0]))
                                      : static_cast<std::int64_t>(row[0]);
    if (i < 0) continue;  // not a point of this rank
    // The point keeps its momentum ρ'V v; a = f/ρ' follows the new inertia (a ghost as its owner).
    const double keep = inertia_[static_cast<std::size_t>(i)] / row[1];
    for (std::size_t c = 3 * static_cast<std::size_t>(i); c < 3 * static_cast<std::size_t>(i) + 3; ++c) {
      state.v[c] *= keep;
      state.a[c] *= keep;
    }
    inertia_[static_cast<std::size_t>(i)] = row[1];
  }
  return limit;
}

void TimeStepControl::adapt(const Simulation& sim, std::span<const std::shared_ptr<ExternalForce>> forces,
                            SolverState& state) {
  if (!adaptive_) return;
  const double dt =
      sim.options().safety_factor * engaged_step_limit(sim, forces, state, sim.options().mass_scaling.enabled);
  if (!(dt < dt_)) return;
  time_base_ = state.time;
  step_base_ = state.step;
  dt_ = dt;
  ++changes_;
}


void TimeStepControl::restore(double dt, double time_base, std::uint64_t step_base, std::span<const double> inertia,
                              double added_mass) {
  dt_ = dt;
  time_base_ = time_base;
  step_base_ = step_base;
  if (!inertia.empty()) {
    inertia_.assign(inertia.begin(), inertia.end());
    mass_added_ = added_mass;
  }
}

}  // namespace pd
