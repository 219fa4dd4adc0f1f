#include "pd/simulation.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "format_number.hpp"
#include "geom/error.hpp"
#include "lps_kernel.hpp"
#include "parallel.hpp"
#include "pd/damage.hpp"
#include "pd/lps.hpp"
#include "pd/surface_correction.hpp"
#include "simulation_detail.hpp"
#include "simulation_records.hpp"

// The Simulation's state and its evaluation (DESIGN §3.1–3.3): bond breaking and the forces
// at the current u, the energies and damage, snapshots. Its setup, time step, integrators and
// ghost rows live in simulation_setup.cpp, time_step_control.cpp, verlet_step.cpp,
// dynamic_relaxation.cpp and ghost_rows.cpp.
namespace pd {

namespace {

using detail::num;

}  // namespace

void Simulation::add_external_force(std::shared_ptr<ExternalForce> force) {
  if (step_control_.fixed())
    throw std::logic_error("Simulation::add_external_force: external forces must be added before "
                           "the time step is fixed (first step, time_step(), restore())");
  forces_.push_back(std::move(force));
  times_.external.push_back(0.0);
  forces_current_ = false;
}

void Simulation::add_prescribed_motion(std::shared_ptr<const PrescribedMotion> motion) {
  for (std::uint32_t i : motion->points())
    if (i >= points_.size())
      throw geom::InputError("prescribed motion: point " + std::to_string(i) + " of " +
                             std::to_string(points_.size()));
  motions_.push_back(std::move(motion));
}

void Simulation::finalize_time_step() {
  if (step_control_.fixed()) return;
  BondSpectrum measure;
  if (options_.bond_step_bound == BondStepBound::measured)
    measure = [this](std::span<const double> kappa) { return bond_frequency_squared(kappa); };
  step_control_.fix(*this, forces_, stable_bulk_modulus_, measure);
}

double Simulation::model_mass() const {
  if (subdomain_) gather_constants();
  const std::array<detail::SumInput, 2> in{{{points_.density, 1, &gathered_density_},
                                            {points_.volume, 1, &gathered_volume_}}};
  return detail::global_ordered_sum(subdomain_.get(), in, [](const auto& x, std::size_t i) { return x[0][i] * x[1][i]; });
}

std::size_t Simulation::mass_scaled_points() const {
  const std::span<const std::uint8_t> owned = subdomain_ ? subdomain_->owned() : std::span<const std::uint8_t>{};
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (owned.empty() || owned[i]) n += inertia()[i] > points_.density[i] ? 1 : 0;
  return static_cast<std::size_t>(subdomain_ ? subdomain_->sum(n) : n);
}

double Simulation::time_step() {
  finalize_time_step();
  return step_control_.time_step();
}

double Simulation::initial_time_step() {
  finalize_time_step();
  return step_control_.initial_time_step();
}

double Simulation::stable_time_step() {
  finalize_time_step();
  return step_control_.stable_time_step();
}

double Simulation::bonds_only_time_step() {
  finalize_time_step();
  return step_control_.bonds_only_time_step();
}

double Simulation::lps_step_limit() {
  finalize_time_step();
  return step_control_.lps_limit();
}

std::uint64_t Simulation::stiff_points() {
  finalize_time_step();
  return step_control_.stiff_points();
}

bool Simulation::uses_affine_fit(std::size_t i) const {
  return options_.surface_correction == SurfaceCorrection::affine && !affine_lps_mode_[i] &&
         bonds_.intact_count[i] == bonds_.offset[i + 1] - bonds_.offset[i];
}

void Simulation::pack_displacements() {
  const std::size_t N = points_.size();
  records_->visit(options_, [&](auto& rec, auto&) {
    using Real = std::decay_t<decltype(rec[0].x[0])>;
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t i = 0; i < N; ++i)
      for (int c = 0; c < 3; ++c) rec[i].u[c] = static_cast<Real>(state_.u[3 * i + c]);
  });
}

void Simulation::evaluate(double time, double dt, bool allow_breaking, bool pack) {
  if (pack) pack_displacements();
  evaluate_bonds(allow_breaking);
  // The contact reads this step's breaks, the ghosts' too.
  if (!ghost_rows_.empty()) ghost_rows_.sync(bonds_, *subdomain_);

  std::fill(f_external_.begin(), f_external_.end(), 0.0);
  for (std::size_t k = 0; k < forces_.size(); ++k) {
    geom::PhaseTimer timer(times_.external[k]);
    forces_[k]->add_forces(*this, ForceEvaluation{time, dt}, f_external_);
  }
  forces_current_ = true;
}

void Simulation::evaluate_bonds(bool allow_breaking) {
  const SolverPoints& P = points_;
  detail::BreakRule rule;
  rule.enabled = options_.damage && allow_breaking;
  rule.min_critical_stretch = min_critical_stretch_;
  rule.critical_stretch = critical_stretch_.data();
  const bool vec = options_.vectorize;
  records_->visit(options_, [&](auto& rec, auto& coef) {
    using Real = std::decay_t<decltype(rec[0].x[0])>;
    {
      geom::PhaseTimer timer(times_.bond_pass1);
      if constexpr (requires { coef[0].t[0]; }) {
        detail::moment_pass(rec.data(), bonds_, rule, [&](std::size_t i, const double* M) {
          const double m = P.weighted_volume[i];
          double* E = &strain_[6 * i];
          double t[6];
          const auto c = lps::force_coefficients(P.bulk_modulus[i], P.shear_modulus[i],
                                                 lps::dilatation(M[0] + M[1] + M[2], m), m);
          if (uses_affine_fit(i)) {
            affine_lps_point_state(&affine_p_inv_[21 * i], M, P.bulk_modulus[i], P.shear_modulus[i],
                                   c.b, E, t);
            theta_[i] = E[0] + E[1] + E[2];
          } else {
            // Plain LPS (T = a I): surface_correction.hpp.
            theta_[i] = lps::dilatation(M[0] + M[1] + M[2], m);
            for (int q = 0; q < 6; ++q) {
              t[q] = q < 3 ? c.a : 0.0;
              E[q] = q < 3 ? theta_[i] / 3.0 : 0.0;
            }
          }
          for (int q = 0; q < 6; ++q) coef[i].t[q] = static_cast<Real>(t[q]);
          coef[i].b = static_cast<Real>(c.b);
        }, vec);
      } else {
        detail::dilatation_pass(rec.data(), bonds_, rule, [&](std::size_t i, const double* sum) {
          theta_[i] = lps::dilatation(sum[0], P.weighted_volume[i]);
          const auto c = lps::force_coefficients(P.bulk_modulus[i], P.shear_modulus[i], theta_[i],
                                                 P.weighted_volume[i]);
          coef[i].a = static_cast<Real>(c.a);
          coef[i].b = static_cast<Real>(c.b);
        }, vec);
      }
    }
    // Ghosts' coefficients come from their owners (their rows are empty here): a, b in
    // plain LPS; T and b in the affine model, computed over the owner's full row, so they
    // carry its choice between the fit and plain LPS (uses_affine_fit) as well.
    if (subdomain_) subdomain_->update_ghosts(coef.data(), sizeof(coef[0]), sizeof(coef[0]));
    geom::PhaseTimer timer(times_.bond_pass2);
    detail::ResidualSums residual;
    if (residual_wanted_) {
      residual_.resize(P.size());
      const bool affine = requires { coef[0].t[0]; };
      residual = {affine ? std::span<const double>(strain_) : std::span<const double>(theta_), residual_};
    }
    detail::force_pass(rec.data(), coef.data(), bonds_, f_internal_, vec, residual);
  });
  residual_current_ = residual_wanted_;
}

void Simulation::update_acceleration() {
  const std::size_t N = points_.size();
  const std::vector<double>& inertia = step_control_.inertia();
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = 3 * i; k < 3 * i + 3; ++k)
      state_.a[k] = (f_internal_[k] + f_external_[k]) / inertia[i];
  // A ghost then integrates exactly as its owner does.
  if (subdomain_) subdomain_->update_ghosts(state_.a.data(), 3 * sizeof(double), 3 * sizeof(double));
}

void Simulation::compute_forces() {
  evaluate(state_.time, 0.0, true, true);
  update_acceleration();
}

std::size_t Simulation::break_bonds(double time) {
  finalize_time_step();
  const std::size_t before = broken_bonds();
  evaluate(time, 0.0, true, true);
  update_acceleration();
  return broken_bonds() - before;
}

void Simulation::gather_constants() const {
  if (constants_gathered_) return;  // the same on every rank: each joins the gathers once
  gathered_density_ = subdomain_->gather_owned(points_.density, 1);
  gathered_volume_ = subdomain_->gather_owned(points_.volume, 1);
  constants_gathered_ = true;
}

double Simulation::kinetic_energy() const {
  if (subdomain_) gather_constants();
  // ρ', which mass scaling changes during the run (gathered each time then).
  const std::array<detail::SumInput, 3> in{
      {{step_control_.inertia(), 1, options_.mass_scaling.enabled ? nullptr : &gathered_density_},
       {points_.volume, 1, &gathered_volume_},
       {state_.v, 3}}};
  return detail::global_ordered_sum(subdomain_.get(), in, [](const auto& x, std::size_t i) {
    const double* v = x[2];
    const double v2 = v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2];
    return 0.5 * x[0][i] * x[1][i] * v2;
  });
}

std::vector<double> Simulation::strain_energy_density() {
  if (!forces_current_) compute_forces();
  const std::size_t N = points_.size();
  const SolverPoints& P = points_;
  const bool affine = options_.surface_correction == SurfaceCorrection::affine;
  std::vector<double> computed;
  if (!residual_current_) {
    // Only the separate pass is timed: a step on the energy schedule adds nothing here.
    geom::PhaseTimer timer(times_.energy);
    computed.assign(N, 0.0);
    records_->visit(options_, [&](auto& rec, auto& coef) {
      if constexpr (requires { coef[0].t[0]; })
        detail::affine_residual_pass(rec.data(), bonds_, strain_, computed, options_.vectorize);
      else
        detail::lps_residual_pass(rec.data(), bonds_, theta_, computed, options_.vectorize);
    });
  }
  const std::vector<double>& res = residual_current_ ? residual_ : computed;
  std::vector<double> W(N);
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    const double K = P.bulk_modulus[i], G = P.shear_modulus[i];
    const double b = lps::force_coefficients(K, G, 0.0, P.weighted_volume[i]).b;
    W[i] = affine && uses_affine_fit(i) ? affine_lps_energy_density(&strain_[6 * i], K, G, b, res[i])
                                        : lps::energy_density(K, theta_[i], b, res[i]);
  }
  return W;
}

double Simulation::elastic_energy() {
  const std::vector<double> W = strain_energy_density();
  if (subdomain_) gather_constants();
  const std::array<detail::SumInput, 2> in{{{points_.volume, 1, &gathered_volume_}, {W, 1}}};
  return detail::global_ordered_sum(subdomain_.get(), in, [](const auto& x, std::size_t i) { return x[0][i] * x[1][i]; });
}

const std::vector<double>& Simulation::damage() const {
  // Bonds only break (restore() resets the key), so an unchanged intact count is an
  // unchanged intact set.
  std::uint64_t intact = 0;
  for (std::size_t i = 0; i < bonds_.points(); ++i) intact += bonds_.intact_count[i];
  if (intact != damage_intact_) {
    damage_ = point_damage(bonds_, options_.influence, horizon_);
    damage_intact_ = intact;
  }
  return damage_;
}

std::size_t Simulation::broken_bonds() const {
  if (!subdomain_) return broken_bond_count(bonds_);
  // Directed bonds of the owned rows (ghost rows are empty), summed over the ranks.
  std::uint64_t directed = 0;
  for (std::size_t i = 0; i < bonds_.points(); ++i)
    directed += bonds_.offset[i + 1] - bonds_.offset[i] - bonds_.intact_count[i];
  return static_cast<std::size_t>(subdomain_->sum(directed) / 2);
}

void Simulation::set_displacement(std::span<const double> u) {
  if (u.size() != state_.u.size())
    throw geom::InputError("set_displacement: " + std::to_string(u.size() / 3) + " rows for " +
                           std::to_string(points_.size()) + " points");
  for (std::size_t k = 0; k < points_.size(); ++k)
    for (int c = 0; c < 3; ++c) state_.u[3 * k + c] = u[3 * points_.input_index[k] + c];
  forces_current_ = false;
}

void Simulation::set_velocity(std::span<const double> v) {
  if (v.size() != state_.v.size())
    throw geom::InputError("set_velocity: " + std::to_string(v.size() / 3) + " rows for " +
                           std::to_string(points_.size()) + " points");
  for (std::size_t k = 0; k < points_.size(); ++k)
    for (int c = 0; c < 3; ++c) state_.v[3 * k + c] = v[3 * points_.input_index[k] + c];
  forces_current_ = false;
}

std::vector<double> Simulation::to_input_order(std::span<const double> internal, int components) const {
  const std::size_t N = points_.size();
  const auto nc = static_cast<std::size_t>(components);
  if (internal.size() != N * nc)
    throw std::invalid_argument("to_input_order: array size does not match points × components");
  std::vector<double> out(internal.size());
  for (std::size_t k = 0; k < N; ++k)
    for (std::size_t c = 0; c < nc; ++c) out[points_.input_index[k] * nc + c] = internal[k * nc + c];
  return out;
}

SolverSnapshot Simulation::snapshot() const {
  SolverSnapshot s;
  s.state = state_;
  s.time_step = step_control_.time_step();
  s.time_base = step_control_.time_base();
  s.step_base = step_control_.step_base();
  if (options_.mass_scaling.enabled) {
    s.inertia = step_control_.inertia();
    s.added_mass = step_control_.added_mass();
  }
  s.topology_hash = topology_hash_;
  s.intact.resize(bonds_.size());
  // Rows hold intact (ascending j) then broken (ascending j); merge back to ascending j.
  for (std::size_t i = 0; i < bonds_.points(); ++i) {
    const std::uint64_t begin = bonds_.offset[i], split = begin + bonds_.intact_count[i],
                        end = bonds_.offset[i + 1];
    std::uint64_t p = begin, q = split, out = begin;
    while (p < split || q < end) {
      const bool take_intact = q == end || (p < split && bonds_.neighbor[p] < bonds_.neighbor[q]);
      s.intact[out++] = take_intact ? 1 : 0;
      (take_intact ? p : q)++;
    }
  }
  for (const auto& f : forces_) {
    const std::span<double> h = f->history();
    s.force_history.emplace_back(h.begin(), h.end());
  }
  return s;
}

void Simulation::restore(const SolverSnapshot& s) {
  finalize_time_step();
  const std::size_t N = points_.size();
  if (s.topology_hash != topology_hash_ || s.intact.size() != bonds_.size())
    throw geom::InputError("restart: the checkpoint's bonds do not match this model and options "
                           "(restart with the same sample file and solver options)");
  if (s.state.u.size() != 3 * N || s.state.v.size() != 3 * N || s.state.a.size() != 3 * N)
    throw geom::InputError("restart: the checkpoint holds " + std::to_string(s.state.u.size() / 3) +
                           " points, the model " + std::to_string(N));
  const double dt = step_control_.time_step(), dt_initial = step_control_.initial_time_step();
  if (step_control_.adaptive()) {
    // The checkpoint's Δt was lowered from this run's first one by the contacts of its past.
    if (!(s.time_step > 0 && s.time_step <= dt_initial) || s.step_base > s.state.step)
      throw geom::InputError("restart: the checkpoint's time step " + num(s.time_step) + " s is not in (0, " +
                             num(dt_initial) + "] s, this run's first step (same options and external forces "
                             "needed)");
  } else if (std::memcmp(&s.time_step, &dt, sizeof dt) != 0 || s.step_base != 0 || s.time_base != 0)
    throw geom::InputError("restart: the checkpoint's time step " + num(s.time_step) +
                           " s differs from this run's " + num(dt) +
                           " s (same options and external forces needed)");
  if (s.inertia.size() != (options_.mass_scaling.enabled ? N : 0))
    throw geom::InputError(std::string("restart: the checkpoint ") +
                           (s.inertia.empty() ? "has no mass-scaled inertia, this run scales masses"
                                              : "has mass-scaled inertia, this run does not scale masses") +
                           " (same options needed)");
  if (s.force_history.size() != forces_.size())
    throw geom::InputError("restart: the checkpoint has " + std::to_string(s.force_history.size()) +
                           " external-force histories, the run " + std::to_string(forces_.size()));
  for (std::size_t f = 0; f < forces_.size(); ++f)
    if (forces_[f]->history().size() != s.force_history[f].size())
      throw geom::InputError("restart: external force " + std::to_string(f) +
                             " has a history of a different size in the checkpoint");

  // Back to the reference order (ascending j, all intact), then break what the checkpoint
  // says is broken: break_bonds_in_row gives the canonical order.
  std::vector<std::uint32_t> none;
  for (std::size_t i = 0; i < N; ++i) {
    bonds_.intact_count[i] = 0;
    detail::break_bonds_in_row(bonds_, i, none);  // all "broken": sorted ascending
    bonds_.intact_count[i] = static_cast<std::uint32_t>(bonds_.offset[i + 1] - bonds_.offset[i]);
  }
  std::vector<std::uint32_t> broken;
  for (std::size_t i = 0; i < N; ++i) {
    broken.clear();
    for (std::uint64_t k = bonds_.offset[i]; k < bonds_.offset[i + 1]; ++k)
      if (!s.intact[k]) broken.push_back(static_cast<std::uint32_t>(k - bonds_.offset[i]));
    if (!broken.empty()) detail::break_bonds_in_row(bonds_, i, broken);
  }
  if (!ghost_rows_.empty()) ghost_rows_.reset(bonds_);
  state_ = s.state;
  step_control_.restore(s.time_step, s.time_base, s.step_base, s.inertia, s.added_mass);
  for (std::size_t f = 0; f < forces_.size(); ++f) {
    const std::span<double> h = forces_[f]->history();
    std::copy(s.force_history[f].begin(), s.force_history[f].end(), h.begin());
  }
  damage_intact_ = ~std::uint64_t{0};
  // θ, the records and the external forces' readings follow from the state; the
  // acceleration is the checkpoint's own, bit for bit.
  evaluate(state_.time, 0.0, false, true);
  forces_current_ = true;
}

}  // namespace pd
