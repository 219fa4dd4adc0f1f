#pragma once
/// @file simulation_records.hpp (private)
/// What the Simulation's source files share: the per-point records the bond loops read
/// (lps_kernel.hpp) in the precision and model of the run, and the phase timer of its
/// profile (PhaseTimes, wall_timer.hpp).
#include <vector>

#include "lps_kernel.hpp"
#include "pd/simulation.hpp"
#include "geom/wall_timer.hpp"

namespace pd {

struct Simulation::Records {
  std::vector<detail::PointRecord<float>> single;
  std::vector<detail::PointRecord<double>> dbl;
  std::vector<detail::LpsCoefficients<float>> lps_single;
  std::vector<detail::LpsCoefficients<double>> lps_double;
  std::vector<detail::AffineCoefficients<float>> affine_single;
  std::vector<detail::AffineCoefficients<double>> affine_double;

  // Calls f(records, coefficients) with the arrays in use.
  template <class F>
  void visit(const SolverOptions& o, F&& f) {
    const bool single_precision = o.precision == Precision::single_precision;
    if (o.surface_correction == SurfaceCorrection::affine) {
      if (single_precision) return f(single, affine_single);
      return f(dbl, affine_double);
    }
    if (single_precision) return f(single, lps_single);
    f(dbl, lps_double);
  }
};

}  // namespace pd
