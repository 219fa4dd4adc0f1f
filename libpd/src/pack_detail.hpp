#pragma once
/// @file pack_detail.hpp (private)
/// The two condensation models of `pack` behind one interface: both start from the placed
/// particles and return their final positions and rigid motions.
#include <cstdint>
#include <vector>

#include "pd/body_force.hpp"
#include "pd/model.hpp"
#include "pd/mould.hpp"
#include "pd/pack.hpp"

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

}  // namespace pd::detail
