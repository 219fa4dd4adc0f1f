#include "pd/loading.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geom/error.hpp"

namespace pd {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::max_strain: return "max-strain";
    case StopReason::max_steps: return "max-steps";
    case StopReason::post_peak: return "post-peak";
    case StopReason::observer: return "observer";
  }
  return "?";
}

UniaxialTest::UniaxialTest(Simulation& sim, std::shared_ptr<LoadingBoundary> boundary,
                           const UniaxialOptions& options)
    : sim_(sim), boundary_(std::move(boundary)) {
  set_options(options);
  sim_.add_external_force(boundary_);
}

void UniaxialTest::set_options(const UniaxialOptions& options) {
  if (!(options.max_strain > 0) || !std::isfinite(options.max_strain))
    throw geom::InputError("uniaxial test: max strain " + std::to_string(options.max_strain) +
                           " must be positive and finite");
  if (!(options.stop_after_peak >= 0 && options.stop_after_peak < 1))
    throw geom::InputError("uniaxial test: stop-after-peak " + std::to_string(options.stop_after_peak) +
                           " must be in [0, 1) (0 = never stop after the peak)");
  if (options.history_every == 0)
    throw geom::InputError("uniaxial test: history_every must be at least 1");
  const RateSchedule& rs = options.rate_schedule;
  if (!(rs.fast_factor >= 1) || !std::isfinite(rs.fast_factor))
    throw geom::InputError("rate schedule: fast factor " + std::to_string(rs.fast_factor) +
                           " must be ≥ 1 and finite (1 = no schedule)");
  if (!(rs.slow_at_broken >= 0 && rs.slow_at_broken < 1))
    throw geom::InputError("rate schedule: slow-down share of broken bonds " + std::to_string(rs.slow_at_broken) +
                           " must be in [0, 1) (default 1e-5)");
  if (!std::isfinite(rs.slow_down_time))
    throw geom::InputError("rate schedule: the slow-down time must be finite (< 0 = automatic)");
  options_ = options;
  // Bonds are stored directed, both ways; a distributed run counts every rank's.
  std::uint64_t directed = sim_.bonds().size();
  if (Subdomain* sub = sim_.subdomain()) directed = sub->sum(directed);
  slow_at_bonds_ = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(rs.slow_at_broken * 0.5 * static_cast<double>(directed))));
  // The observer's rows read the strain energy: their steps sum it inside the force pass.
  sim_.set_energy_schedule(options.history_every);
}

Measurement UniaxialTest::measure(bool with_elastic_energy) const {
  Measurement m;
  const SolverState& s = sim_.state();
  const PlatenReading r = boundary_->reading();
  m.step = s.step;
  m.time = s.time;
  m.strain = boundary_->approach(s.time) / boundary_->initial_height();
  if (extensometer_) m.strain_extensometer = extensometer_->strain(sim_);
  m.top_force = r.top_force;
  m.bottom_force = r.bottom_force;
  m.stress = 0.5 * (r.top_force + r.bottom_force) / boundary_->area();
  m.kinetic_energy = sim_.kinetic_energy();
  m.elastic_energy = with_elastic_energy ? sim_.elastic_energy() : std::numeric_limits<double>::quiet_NaN();
  m.broken_bonds = sim_.broken_bonds();
  m.contacts = r.contacts;
  return m;
}

bool UniaxialTest::stop_now(StopReason& reason, bool after_ramp) {
  const SolverState& s = sim_.state();
  const PlatenReading r = boundary_->reading();
  const double stress = 0.5 * (r.top_force + r.bottom_force) / boundary_->area();
  const double strain = boundary_->approach(s.time) / boundary_->initial_height();
  const double p = boundary_->confining_pressure(s.time);
  // A confined run's peak counts from the axial loading on: in the isotropic stage the servo
  // can carry σ₁ above p (a CGM sample at 2 MPa reached σ₁ 5.2 MPa), and that peak would stop
  // the run as post-peak as soon as the axial loading starts from q ≈ 0.
  if (stress > state_.peak_stress && (p == 0 || after_ramp)) {
    state_.peak_stress = stress;
    state_.peak_strain = strain;
    state_.peak_step = s.step;
  }
  if (strain >= options_.max_strain) {
    reason = StopReason::max_strain;
    return true;
  }
  if (options_.max_steps > 0 && s.step >= options_.max_steps) {
    reason = StopReason::max_steps;
    return true;
  }
  // The post-peak rule on the deviatoric stress q = σ₁ − σ₃ (σ₃ = 0 uniaxial): a confined
  // sample's σ₁ may never fall to a fraction of its peak, its q does.
  if (options_.stop_after_peak > 0 && sim_.options().damage && after_ramp &&
      stress - p < options_.stop_after_peak * (state_.peak_stress - p) && sim_.broken_bonds() > 0) {
    reason = StopReason::post_peak;
    return true;
  }
  return false;
}

void UniaxialTest::restore(const UniaxialState& s) {
  state_ = s;
  if (std::isfinite(s.slowed_at)) slow_down(s.slowed_at);
}

void UniaxialTest::slow_down(double time) {
  const RateSchedule& rs = options_.rate_schedule;
  state_.slowed_at = time;
  boundary_->change_speed(time, 1.0 / rs.fast_factor,
                          rs.slow_down_time >= 0 ? rs.slow_down_time : 4.0 * boundary_->transit_time());
}

void UniaxialTest::follow_rate_schedule() {
  if (options_.rate_schedule.fast_factor == 1 || std::isfinite(state_.slowed_at)) return;
  // An integer over every rank: the same step on any rank or thread count.
  if (sim_.broken_bonds() >= slow_at_bonds_) slow_down(sim_.state().time);
}

StopReason UniaxialTest::run(const std::function<bool(const Measurement&)>& observer,
                             const std::function<bool(std::uint64_t)>& after_step) {
  for (;;) {
    sim_.step();
    follow_rate_schedule();
    const SolverState& s = sim_.state();
    StopReason reason{};
    const bool stop = stop_now(reason, s.time > boundary_->ramp_time());
    if (observer && (stop || s.step % options_.history_every == 0)) {
      if (!observer(measure(true)) && !stop) return StopReason::observer;
    }
    if (stop) return reason;
    if (after_step && !after_step(s.step)) return StopReason::observer;
  }
}

StopReason UniaxialTest::run_relaxation(const RelaxationOptions& ro,
                                        const std::function<bool(const Measurement&)>& observer,
                                        const std::function<bool(std::uint64_t)>& after_step) {
  if (!(ro.strain_increment > 0) || !std::isfinite(ro.strain_increment))
    throw geom::InputError("relaxation: strain increment " + std::to_string(ro.strain_increment) +
                           " must be positive (default 5e-5)");
  if (options_.rate_schedule.fast_factor != 1)
    throw geom::InputError("relaxation: the rate schedule is for the explicit integrator (adr has no rate)");
  if (sim_.options().bond_step_bound == BondStepBound::measured)
    throw geom::InputError("relaxation: the measured bond step bound is for the explicit integrator (adr steps "
                           "with a fictitious density); use --bond-step-bound estimate");
  const double H0 = boundary_->initial_height();
  const double dd = ro.strain_increment * H0;
  // The boundary's time at which the approach is d (approach is non-decreasing in t).
  auto time_for = [&](double d) {
    double lo = 0, hi = std::max(boundary_->ramp_time(), 1e-9);
    while (boundary_->approach(hi) < d) lo = hi, hi *= 2;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (boundary_->approach(mid) < d ? lo : hi) = mid;
    }
    return hi;
  };
  // The load step of the current state (0 at the start; a restart continues after it).
  std::uint64_t k = static_cast<std::uint64_t>(std::llround(boundary_->approach(sim_.state().time) / dd));
  for (;;) {
    ++k;
    const double t = time_for(static_cast<double>(k) * dd);
    RelaxationResult r = sim_.relax(t, ro);
    ++totals_.relaxations;
    if (!r.converged) ++totals_.unconverged;
    std::uint32_t cycles = 0;
    while (sim_.options().damage) {
      if (cycles == ro.max_break_cycles) {
        ++totals_.capped_steps;
        break;
      }
      if (sim_.break_bonds(t) == 0) break;
      ++cycles;
      ++totals_.break_cycles;
      r = sim_.relax(t, ro);
      ++totals_.relaxations;
      if (!r.converged) ++totals_.unconverged;
      // A failing sample may cascade through many cycles at one load step: the post-peak
      // rule is checked after each (the peak itself only after the load step).
      const PlatenReading now = boundary_->reading();
      const double stress = 0.5 * (now.top_force + now.bottom_force) / boundary_->area();
      if (options_.stop_after_peak > 0 && stress < options_.stop_after_peak * state_.peak_stress) break;
    }
    ++totals_.load_steps;
    StopReason reason{};
    const bool stop = stop_now(reason, true);
    // Rows at multiples of the load step, not of the steps of this session, so that a restart
    // from any load step keeps the uninterrupted run's rows.
    if (observer && (stop || k % options_.history_every == 0)) {
      if (!observer(measure(true)) && !stop) return StopReason::observer;
    }
    if (stop) return reason;
    if (after_step && !after_step(k)) return StopReason::observer;
  }
}

}  // namespace pd
