// The explicit time integration (DESIGN §3.5): Simulation::step, one velocity-Verlet step
// with the prescribed motions imposed on their points.
#include <optional>

#include "parallel.hpp"
#include "pd/simulation.hpp"
#include "simulation_records.hpp"

namespace pd {


void Simulation::impose_motion(double t0, double t1, double dt) {
  double* u = state_.u.data();
  double* v = state_.v.data();
  records_->visit(options_, [&](auto& rec, auto&) {
    using Real = std::decay_t<decltype(rec[0].x[0])>;
    for (const auto& m : motions_) {
      const auto d0 = m->displacement(t0), d1 = m->displacement(t1);
      for (std::uint32_t i : m->points())
        for (int c = 0; c < 3; ++c) {
          u[3 * i + c] = d1[c];
          // The half-step velocity the drift implies: (u(t1) − u(t0))/Δt.
          v[3 * i + c] = (d1[c] - d0[c]) / dt;
          rec[i].u[c] = static_cast<Real>(d1[c]);
        }
    }
  });
}

void Simulation::step() {
  finalize_time_step();
  if (!forces_current_) compute_forces();
  step_control_.adapt(*this, forces_, state_);
  const double dt = step_control_.time_step();
  const std::size_t N = points_.size();
  double* u = state_.u.data();
  double* v = state_.v.data();
  double* a = state_.a.data();
  std::optional<geom::PhaseTimer> timer(std::in_place, times_.integration);
  // Kick, drift and the records' displacements in one sweep (one barrier).
  records_->visit(options_, [&](auto& rec, auto&) {
    using Real = std::decay_t<decltype(rec[0].x[0])>;
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) {
        v[k] += 0.5 * dt * a[k];
        u[k] += dt * v[k];
        rec[i].u[k - 3 * i] = static_cast<Real>(u[k]);
      }
  });
  const double t0 = state_.time;
  state_.step += 1;
  // t from the step count since Δt last changed, not accumulated (no drift of t over a
  // run; a restart reproduces it exactly).
  state_.time = step_control_.time_base() + static_cast<double>(state_.step - step_control_.step_base()) * dt;
  if (!motions_.empty()) impose_motion(t0, state_.time, dt);
  timer.reset();
  residual_wanted_ = energy_every_ > 0 && state_.step % energy_every_ == 0;
  evaluate(state_.time, dt, true, false);
  residual_wanted_ = false;
  timer.emplace(times_.integration);
  const std::vector<double>& inertia = step_control_.inertia();
  if (subdomain_) {
    update_acceleration();
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t k = 0; k < 3 * N; ++k) v[k] += 0.5 * dt * a[k];
  } else {
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) {
        a[k] = (f_internal_[k] + f_external_[k]) / inertia[i];
        v[k] += 0.5 * dt * a[k];
      }
  }
  for (const auto& m : motions_) {
    const auto vel = m->velocity(state_.time);
    for (std::uint32_t i : m->points())
      for (int c = 0; c < 3; ++c) v[3 * i + c] = vel[c];
  }
}

}  // namespace pd
