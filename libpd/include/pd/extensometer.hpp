#pragma once
/// @file extensometer.hpp
/// A virtual extensometer over the middle half of a compression sample (issue #18 part 4,
/// DESIGN.md §3.5): the strain the experiment's LVDTs measured, free of the bedding at the
/// platens that the platen approach includes.
///
/// Two thin bands of sample points (rock and cement bodies; platen bodies never count) lie
/// around the gauge planes at ¼ H and ¾ H above the bottom platen face. The strain is
///
///   ε_ext = −(ū_top − ū_bottom) / L,
///
/// ū the volume-weighted mean axial displacement n·u of a band's points and L the reference
/// distance between the bands' volume-weighted mean heights n·x (≈ H/2): positive in
/// compression, as the platen strain approach/H₀. L is measured rather than taken as H/2 because
/// a band of a lattice holds whole point layers, whose mean height is off the plane by up to
/// h/2: dividing by H/2 would bias the strain by up to 2h/H (13 % for the smoke sample's
/// 2 mm points in 30 mm), dividing by L makes a homogeneous strain exact.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pd/model.hpp"

namespace pd {

class Simulation;

struct ExtensometerOptions {
  std::array<double, 3> axis{0, 0, 1};  ///< sample axis (normalised internally)
  double bottom_plane = 0;              ///< height axis·x of the lower gauge plane [m]
  double top_plane = 0;                 ///< height axis·x of the upper gauge plane [m]
  /// Half-thickness of each band [m]: the sample points with |axis·x − plane| ≤ this.
  double half_thickness = 0;
};

/// The gauge of a sample (DESIGN §2 /sample): planes at platen_bottom + H/4 and + 3H/4 with
/// H = platen_top − platen_bottom (the sample's height between the platen faces, in both
/// platen modes), and the half-thickness 0.55 h, h the median point spacing V^(1/3) of the
/// sample points. 0.55 h holds one point layer of a lattice, two where a plane falls midway
/// between layers: the 10 % over h/2 keeps a layer on a band edge from being lost to
/// rounding, so that a lattice band is never empty, and the band stays thin (a point layer,
/// 2 mm of the smoke sample's 30 mm) like the LVDT's clamping ring.
/// @throws geom::InputError if the model has no /sample, H ≤ 0 or no sample points
ExtensometerOptions extensometer_options(const Model& model);

/// The two bands of a simulation's points and their reference centroids. Under MPI (a
/// Simulation with a subdomain) the constructor and strain() are collective: each rank sends
/// its owned band points to rank 0, which sums them in ascending global index, the serial
/// run's order, and broadcasts the result — bit for bit the single process's value, whatever
/// the rank or thread count (the sums are sequential over the few band points).
class Extensometer {
 public:
  /// @param[in] sim  the simulation (its points, bodies and, under MPI, subdomain)
  /// @param[in] opt  planes and band thickness
  /// @throws geom::InputError for a zero axis, a non-positive half-thickness, planes not in
  ///   ascending order, or a band without sample points (names the band and its height)
  Extensometer(const Simulation& sim, const ExtensometerOptions& opt);

  /// ε_ext at the simulation's current displacement [-] (compression > 0).
  double strain(const Simulation& sim) const;
  /// L: reference distance between the bands' volume-weighted mean heights [m].
  double gauge_length() const { return gauge_length_; }
  /// Number of sample points in the lower (0) or upper (1) band, over all ranks.
  std::size_t band_points(int band) const { return count_[band]; }

 private:
  // Σ V (n·u) of each band, summed in ascending (global) point order on every rank.
  std::array<double, 2> displacement_sums(const Simulation& sim) const;

  std::array<double, 3> n_{};
  std::vector<std::uint32_t> points_;  // #K local indices of the owned band points, ascending
  std::vector<double> band_;           // #K 0 lower band, 1 upper band
  std::array<double, 2> volume_{};     // Σ V of each band [m³]
  std::array<std::size_t, 2> count_{};
  double gauge_length_ = 0;            // L [m]
};

}  // namespace pd
