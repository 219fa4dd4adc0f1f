#include "pd/extensometer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "format_number.hpp"
#include "geom/error.hpp"
#include "pd/simulation.hpp"

namespace pd {

namespace {

using detail::num;

/// Σ V, Σ V q and the count of each band over rows (band, V, q), in row order. One function
/// for the serial run and for rank 0 of a distributed one, so that both round (and contract
/// to FMAs) alike.
/// @return {ΣV₀, ΣV₁, ΣVq₀, ΣVq₁, n₀, n₁}
std::array<double, 6> band_sums(std::span<const double> rows) {
  std::array<double, 6> s{};
  for (std::size_t k = 0; 3 * k + 2 < rows.size(); ++k) {
    const int b = rows[3 * k] == 0 ? 0 : 1;
    s[b] += rows[3 * k + 1];
    s[2 + b] += rows[3 * k + 1] * rows[3 * k + 2];
    s[4 + b] += 1;
  }
  return s;
}

/// band_sums over the owned band points of every rank, in ascending global order (rank 0
/// sums, every rank gets the result); the rows themselves in serial.
std::array<double, 6> global_band_sums(const Simulation& sim, std::span<const std::uint32_t> points,
                                       const std::vector<double>& rows) {
  Subdomain* sub = sim.subdomain();
  if (!sub) return band_sums(rows);
  const GatheredRows all = sub->gather_rows(points, rows, 3);
  std::array<double, 6> s{};
  if (sub->rank() == 0) s = band_sums(all.values);
  sub->broadcast(s);
  return s;
}

}  // namespace

ExtensometerOptions extensometer_options(const Model& model) {
  if (!model.sample)
    throw geom::InputError("extensometer: the model holds no /sample; run cement first");
  const SampleInfo& s = *model.sample;
  const double H = s.platen_top - s.platen_bottom;
  if (!(H > 0) || !std::isfinite(H))
    throw geom::InputError("extensometer: the sample's height between the platens, platen_top − platen_bottom = " +
                           num(H) + " m, must be positive; re-run cement");
  const double h = sample_point_spacing(model);
  if (std::isnan(h)) throw geom::InputError("extensometer: the sample has no rock or cement points");
  ExtensometerOptions o;
  o.axis = s.axis;
  o.bottom_plane = s.platen_bottom + 0.25 * H;
  o.top_plane = s.platen_bottom + 0.75 * H;
  o.half_thickness = 0.55 * h;
  return o;
}

Extensometer::Extensometer(const Simulation& sim, const ExtensometerOptions& opt) {
  const double len = std::sqrt(opt.axis[0] * opt.axis[0] + opt.axis[1] * opt.axis[1] + opt.axis[2] * opt.axis[2]);
  if (!(len > 0) || !std::isfinite(len)) throw geom::InputError("extensometer: the axis is zero or not finite");
  for (int c = 0; c < 3; ++c) n_[c] = opt.axis[c] / len;
  if (!(opt.half_thickness > 0) || !std::isfinite(opt.half_thickness))
    throw geom::InputError("extensometer: the band half-thickness " + num(opt.half_thickness) + " m must be positive");
  if (!(opt.bottom_plane < opt.top_plane))
    throw geom::InputError("extensometer: the lower gauge plane (" + num(opt.bottom_plane) +
                           " m) must lie below the upper one (" + num(opt.top_plane) + " m)");
  const SolverPoints& P = sim.points();
  const std::span<const std::uint8_t> owned =
      sim.subdomain() ? sim.subdomain()->owned() : std::span<const std::uint8_t>{};
  const double planes[2] = {opt.bottom_plane, opt.top_plane};
  std::vector<double> rows;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!owned.empty() && !owned[i]) continue;
    if (sim.body_kind()[P.body[i]] == BodyKind::platen) continue;
    const double z = n_[0] * P.x[3 * i] + n_[1] * P.x[3 * i + 1] + n_[2] * P.x[3 * i + 2];
    for (int b = 0; b < 2; ++b)
      if (std::abs(z - planes[b]) <= opt.half_thickness) {
        points_.push_back(static_cast<std::uint32_t>(i));
        band_.push_back(b);
        rows.insert(rows.end(), {static_cast<double>(b), P.volume[i], z});
        break;  // the bands are far apart (H/2) against their thickness
      }
  }
  const std::array<double, 6> s = global_band_sums(sim, points_, rows);
  for (int b = 0; b < 2; ++b) {
    count_[b] = static_cast<std::size_t>(s[4 + b]);
    volume_[b] = s[b];
    if (count_[b] == 0)
      throw geom::InputError("extensometer: no sample point lies within " + num(opt.half_thickness) +
                             " m of the " + (b ? "upper" : "lower") + " gauge plane at " + num(planes[b]) +
                             " m; give a thicker band");
  }
  gauge_length_ = s[3] / volume_[1] - s[2] / volume_[0];
}

std::array<double, 2> Extensometer::displacement_sums(const Simulation& sim) const {
  const std::vector<double>& u = sim.state().u;
  std::vector<double> rows;
  rows.reserve(3 * points_.size());
  for (std::size_t k = 0; k < points_.size(); ++k) {
    const std::size_t i = points_[k];
    const double d = n_[0] * u[3 * i] + n_[1] * u[3 * i + 1] + n_[2] * u[3 * i + 2];
    rows.insert(rows.end(), {band_[k], sim.points().volume[i], d});
  }
  const std::array<double, 6> s = global_band_sums(sim, points_, rows);
  return {s[2], s[3]};
}

double Extensometer::strain(const Simulation& sim) const {
  const std::array<double, 2> sum = displacement_sums(sim);
  // (ū_bottom − ū_top)/L rather than −(ū_top − ū_bottom)/L: the same number (IEEE negation
  // is exact), but +0 rather than −0 in the unloaded first row.
  return (sum[0] / volume_[0] - sum[1] / volume_[1]) / gauge_length_;
}

}  // namespace pd
