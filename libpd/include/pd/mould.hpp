#pragma once
/// @file mould.hpp
/// The packing mould (docs/pack.md §2): a rigid vertical cylinder wall and a flat floor, and
/// the penalty contact of material points with them, with damping and stick–slip friction
/// (the same laws as the touch-aware contact, DESIGN.md §3.4). Plain arrays, so that the
/// rigid-body model and the PD model (mould_force.hpp) share it.
#include <cstdint>
#include <span>
#include <vector>

namespace pd {

/// A cylinder of diameter D about the z axis through (0, 0), open at the top, on a floor.
struct Mould {
  double diameter = 0.05;  ///< inner diameter D [m] (the paper: 50 mm)
  double floor_z = 0;      ///< height of the floor [m]
};

struct MouldContactOptions {
  double friction = 0.5;       ///< Coulomb μ between the points and the mould, ≥ 0
  double damping_ratio = 0.05; ///< ζ of each point's normal spring, in [0, 1)
};

/// Point i (a ball of radius r_i about y_i) touches the wall when its overlap
/// g = |y_i,xy| + r_i − D/2 > 0, and the floor when g = z_floor + r_i − z_i > 0. The normal force
/// N = max(0, k_i g + 2ζ sqrt(m_i k_i) v_n) pushes it back along the inward normal (v_n its
/// speed into the mould); friction is a tangential stick spring of the same stiffness k_i on
/// the slip, capped at μN (the spring is turned into the current tangent plane each step and
/// dropped when the point leaves). Each point gathers its own force: deterministic.
class MouldContact {
 public:
  /// @param[in] mould      geometry
  /// @param[in] opt        friction and damping
  /// @param[in] stiffness  #N k_i [N/m] per unit overlap; 0: the point never touches the mould
  /// @param[in] mass       #N m_i [kg] of the dashpot
  /// @throws geom::InputError for a non-positive diameter, μ < 0, ζ ∉ [0, 1), negative or
  ///         non-finite stiffness or mass, or arrays of different lengths
  MouldContact(const Mould& mould, const MouldContactOptions& opt, std::span<const double> stiffness,
               std::span<const double> mass);

  /// Forces at the current configuration.
  /// @param[in] y       #N×3 current positions [m]
  /// @param[in] v       #N×3 velocities [m/s]
  /// @param[in] radius  #N point radii [m]
  /// @param[in] dt      time since the last evaluation [s]; 0 re-evaluates without advancing
  ///                    the friction springs
  void evaluate(std::span<const double> y, std::span<const double> v, std::span<const double> radius, double dt);
  /// The same, checking only the listed points (the others are known to be clear of the
  /// mould, e.g. by a bounding sphere of their body).
  /// @param[in] candidates  point indices, ascending
  void evaluate(std::span<const double> y, std::span<const double> v, std::span<const double> radius, double dt,
                std::span<const std::uint32_t> candidates);

  /// #N×3 force of the mould on each point at the last evaluation [N].
  std::span<const double> force() const { return force_; }
  /// Points with a non-zero force, ascending.
  std::span<const std::uint32_t> loaded_points() const { return loaded_; }
  /// #N×6 friction springs (wall tx ty tz, floor tx ty tz) [N].
  std::span<double> history() { return springs_; }
  /// Largest overlap g over the points at the last evaluation [m] (0 when none touches).
  double max_overlap() const { return max_overlap_; }
  const Mould& mould() const { return mould_; }

 private:
  Mould mould_;
  MouldContactOptions opt_;
  void evaluate_points(std::span<const double> y, std::span<const double> v, std::span<const double> radius,
                       double dt, const std::uint32_t* list, std::size_t count);
  std::vector<double> k_, m_;
  std::vector<double> force_, springs_, overlap_;
  std::vector<std::uint32_t> loaded_;
  double max_overlap_ = 0;
};

}  // namespace pd
