#include "pd/critical_stretch.hpp"

#include <cmath>
#include <string>

#include "geom/error.hpp"

namespace pd {

double critical_stretch_from_energy_release_rate(double G0, double K, double G, double delta) {
  auto bad = [](double v) { return !(v > 0) || !std::isfinite(v); };
  if (bad(G0) || bad(K) || bad(G) || bad(delta))
    throw geom::InputError("critical stretch from G0: G0 = " + std::to_string(G0) +
                           " J/m², K = " + std::to_string(K) + " Pa, G = " + std::to_string(G) +
                           " Pa and δ = " + std::to_string(delta) +
                           " m must all be positive and finite");
  // Paper eq. 9.
  const double c = 3.0 * G + std::pow(0.75, 4) * (K - 5.0 * G / 3.0);
  if (!(c > 0))
    throw geom::InputError("critical stretch from G0: 3G + (3/4)^4 (K − 5G/3) = " + std::to_string(c) +
                           " Pa is not positive for K = " + std::to_string(K) + ", G = " +
                           std::to_string(G) + "; give the critical stretch directly");
  return std::sqrt(G0 / (c * delta));
}

}  // namespace pd
