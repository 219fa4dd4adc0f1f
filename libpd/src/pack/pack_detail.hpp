#pragma once
/// @file pack_detail.hpp (private)
/// The two condensation models of `pack` behind one interface: both start from the placed
/// particles and return their final positions and rigid motions.
#include <cmath>
#include <cstdint>
#include <vector>

#include "pd/body_force.hpp"
#include "pd/model.hpp"
#include "pd/mould.hpp"
#include "pd/pack.hpp"
#include "geom/wall_timer.hpp"

namespace pd::detail {

/// The start of a run.
struct PackStart {
  const Model* placed = nullptr;  ///< the placed particles (points at their initial positions)
  Mould mould;
  BodyForceField field;
  double mean_size = 0;           ///< d̄ [m]
  double reference_energy = 0;    ///< E_ref = Σ M g d̄ [J]
};

/// The end of a run.
struct PackEnd {
  std::vector<double> y;              ///< #N×3 final point positions [m]
  std::vector<double> rotation;       ///< #B×4 rotation from the placed to the final body
  std::vector<double> centroid;       ///< #B×3 final centroid [m] (placed centroid ↦ this)
  std::vector<double> placed_centroid;  ///< #B×3 centroid of the placed body [m]
  std::vector<double> contact_force;  ///< #N×3 contact force per point (particles + mould) [N]
  std::vector<double> history;        ///< #R×3 (step, E_k [J], unbalanced ratio)
  double coordination_number = 0;
  double contact_stiffness = 0;
  std::uint64_t searches = 0;
  PackReport report;                  ///< steps, time, Δt, converged, ratios, wall time
};

PackEnd run_rigid(const PackStart& start, const PackOptions& opt);
PackEnd run_pd(const PackStart& start, const PackOptions& opt);

/// Whether the rest criteria hold (and the progress callback).
struct RestCheck {
  double kinetic_ratio = 0, unbalanced = 0;
  bool at_rest(const PackOptions& opt) const {
    return kinetic_ratio <= opt.kinetic_tolerance && unbalanced <= opt.unbalanced_tolerance;
  }
};

/// The condensation loop both models share: from the state after the first force
/// evaluation, `step()` advances one step until the rest criteria hold at a check (every
/// opt.check_every steps) or max_time is reached. Fills end.history (a row per check, and
/// one at the start) and end.report's steps, time, converged, ratios and wall time.
/// @param[in]     dt     the time step [s]
/// @param[in]     e_ref  E_ref of the kinetic ratio [J]
/// @param[in]     step   void(): one step
/// @param[in]     check  RestCheck(): the rest measures now
/// @param[in,out] end    the run's record
template <class Step, class Check>
void run_to_rest(double dt, const PackOptions& opt, double e_ref, Step step, Check check, PackEnd& end) {
  const geom::WallTimer timer;
  PackReport& rep = end.report;
  rep.time_step = dt;
  RestCheck last = check();
  end.history.insert(end.history.end(), {0.0, last.kinetic_ratio * e_ref, last.unbalanced});
  const std::uint64_t max_steps = static_cast<std::uint64_t>(std::ceil(opt.max_time / dt));
  const std::uint64_t every = static_cast<std::uint64_t>(opt.check_every > 1 ? opt.check_every : 1);
  std::uint64_t n = 0;
  while (n < max_steps) {
    step();
    ++n;
    if (n % every != 0 && n != max_steps) continue;
    last = check();
    end.history.insert(end.history.end(), {static_cast<double>(n), last.kinetic_ratio * e_ref, last.unbalanced});
    if (opt.progress) opt.progress({n, n * dt, opt.max_time, last.kinetic_ratio, last.unbalanced});
    if (last.at_rest(opt)) {
      rep.converged = true;
      break;
    }
  }
  rep.wall_seconds = timer.seconds();
  rep.steps = n;
  rep.time = static_cast<double>(n) * dt;
  rep.kinetic_ratio = last.kinetic_ratio;
  rep.unbalanced = last.unbalanced;
}

}  // namespace pd::detail
