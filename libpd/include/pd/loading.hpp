#pragma once
/// @file loading.hpp
/// Uniaxial compression run: steps, measurements and stopping rules (DESIGN.md §3.5, §3.6).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>

#include "pd/extensometer.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"

namespace pd {

/// One row of the history (DESIGN §2 /history).
struct Measurement {
  std::uint64_t step = 0;
  double time = 0;            ///< [s]
  double strain = 0;          ///< platen approach / H₀ [-]
  /// Extensometer strain over the middle half (extensometer.hpp), compression > 0 [-];
  /// NaN without an extensometer (UniaxialTest::set_extensometer)
  double strain_extensometer = std::numeric_limits<double>::quiet_NaN();
  double stress = 0;          ///< mean platen reaction / (π D²/4), compression > 0 [Pa]
  double top_force = 0;       ///< [N]
  double bottom_force = 0;    ///< [N]
  double kinetic_energy = 0;  ///< [J]
  double elastic_energy = 0;  ///< [J] (NaN when not computed, see UniaxialOptions::history_every)
  std::size_t broken_bonds = 0;
  std::size_t contacts = 0;   ///< points touching a platen
};

/// The rate schedule (issue #22 lever 2; docs/solver.md §6): the boundary is built at
/// fast_factor × the strain rate and the test slows it down to the strain rate once the
/// sample starts to break. Bonds are linear elastic until they break, so before the first
/// breaks the rate only has to stay quasi-static (the start ramp keeps the sample's response
/// free of waves); the damage, which is rate sensitive, runs at the strain rate.
struct RateSchedule {
  /// Loading at this multiple of the strain rate until the slow-down; 1: no schedule
  double fast_factor = 1;
  /// The slow-down starts after the first step at which at least this share of the bonds is
  /// broken (at least one bond)
  double slow_at_broken = 1e-5;
  /// Length of the slow-down's half-cosine [s]; < 0: four transit times of the stiffest
  /// sample material (LoadingBoundary::transit_time)
  double slow_down_time = -1;
};

struct UniaxialOptions {
  double max_strain = 0.01;       ///< stop when the strain reaches this (--max-strain)
  std::uint64_t max_steps = 0;    ///< stop after this many steps in all; 0: no limit (--steps)
  /// Stop after the peak once σ < stop_after_peak × peak (--stop-after-peak); 0: never. The
  /// rule waits for damage (a broken bond) and for the end of the speed ramp, so elastic
  /// oscillations at the start cannot trigger it.
  double stop_after_peak = 0.7;
  /// The observer sees every history_every-th step (and the last). The elastic energy of
  /// those steps is summed inside their force pass (Simulation::set_energy_schedule); only a
  /// last step off the schedule costs one extra bond pass.
  std::uint64_t history_every = 10;
  /// Fast loading until the damage starts (explicit run only); none by default.
  RateSchedule rate_schedule;
};

/// Why a run stopped.
enum class StopReason { max_strain, max_steps, post_peak, observer };
const char* to_string(StopReason r);

/// Peak tracking; part of a checkpoint.
struct UniaxialState {
  double peak_stress = 0;         ///< [Pa]
  double peak_strain = 0;         ///< strain at the peak [-]
  std::uint64_t peak_step = 0;
  /// Time the rate schedule's slow-down started [s]; ∞: not (yet)
  double slowed_at = std::numeric_limits<double>::infinity();
};

/// Drives a Simulation loaded by a LoadingBoundary until a stopping rule fires.
class UniaxialTest {
 public:
  /// Adds `boundary` to the simulation's external forces.
  UniaxialTest(Simulation& sim, std::shared_ptr<LoadingBoundary> boundary,
               const UniaxialOptions& options = {});

  /// Steps until max strain, max steps, post-peak drop, or a callback returns false.
  /// @param observer    called with the measurement every history_every steps and at the end;
  ///                    empty: none
  /// @param after_step  called after every step that did not end the run, after the observer,
  ///                    with the step count, so that frames and checkpoints can keep their own
  ///                    intervals whatever the history's; empty: none
  StopReason run(const std::function<bool(const Measurement&)>& observer = {},
                 const std::function<bool(std::uint64_t)>& after_step = {});

  /// Quasi-static loading by load steps (pdsolve --integrator adr): step k moves the platens
  /// to the approach k · strain_increment · H₀ (the boundary's time for it, found by
  /// bisection of approach(t)), relaxes the sample (Simulation::relax), breaks the bonds past
  /// s_c and relaxes again until none breaks (at most max_break_cycles times), then measures.
  /// The stopping rules are those of run() (max_steps counts relaxation iterations; the
  /// post-peak rule needs a broken bond, not the ramp's end); the observer sees every
  /// load step k that is a multiple of history_every, and the last; after_step sees every
  /// load step that did not end the run, with k. Continues after the load step of the current
  /// state (a restart).
  StopReason run_relaxation(const RelaxationOptions& relaxation,
                            const std::function<bool(const Measurement&)>& observer = {},
                            const std::function<bool(std::uint64_t)>& after_step = {});
  /// Totals of run_relaxation so far (this object).
  const RelaxationTotals& relaxation_totals() const { return totals_; }

  /// The measurement at the current state.
  /// @param with_elastic_energy  false: skip the extra bond pass (elastic_energy = NaN)
  Measurement measure(bool with_elastic_energy = true) const;

  const UniaxialState& state() const { return state_; }
  /// Takes the peak and the rate schedule's slow-down (applied to the boundary) of a checkpoint.
  void restore(const UniaxialState& s);
  const UniaxialOptions& options() const { return options_; }
  /// Changes the stopping rules and the observer cadence (e.g. for a restart); the state
  /// (peak) is kept. @throws geom::InputError as the constructor
  void set_options(const UniaxialOptions& options);
  LoadingBoundary& boundary() const { return *boundary_; }
  /// Measures the extensometer strain too (Measurement::strain_extensometer); null: not.
  void set_extensometer(std::shared_ptr<const Extensometer> extensometer) { extensometer_ = std::move(extensometer); }

 private:
  Simulation& sim_;
  std::shared_ptr<LoadingBoundary> boundary_;
  std::shared_ptr<const Extensometer> extensometer_;
  // Tracks the peak and applies the stopping rules after a step or load step.
  bool stop_now(StopReason& reason, bool after_ramp);
  // The rate schedule: slows the boundary down once enough bonds are broken.
  void follow_rate_schedule();
  // The schedule's slow-down from `time` on.
  void slow_down(double time);

  UniaxialOptions options_;
  UniaxialState state_;
  std::size_t slow_at_bonds_ = 0;  // broken bonds that start the slow-down
  RelaxationTotals totals_;
};

}  // namespace pd
