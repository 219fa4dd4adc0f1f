#pragma once
/// @file body_force.hpp
/// The body force that condenses a packing (paper §4.1: |f| = ρg), and its form as an
/// external force of a PD Simulation.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "pd/external_force.hpp"

namespace pd {

class Simulation;

/// The body force field per unit mass: a constant magnitude g along a direction field.
struct BodyForceField {
  enum class Kind {
    /// −e_z everywhere: a sample poured onto the mould's floor.
    gravity,
    /// Towards `centre` from every point, (c − y)/|c − y|: a central field, the same in every
    /// direction, pulling the particles towards the mould's axis and its mid-plane at once.
    /// docs/pack.md §3 reads the paper's "isotropic body force field" so.
    isotropic,
  };
  Kind kind = Kind::gravity;
  double magnitude = 9.81;               ///< g = |f|/ρ [m/s²]
  std::array<double, 3> centre{0, 0, 0}; ///< c of the isotropic field [m]

  /// f/ρ at y [m/s²]; zero at the centre of the isotropic field.
  /// @param[in] y 3 coordinates [m]
  std::array<double, 3> acceleration(const double y[3]) const;
};

const char* to_string(BodyForceField::Kind k);
/// @throws geom::InputError for a name other than gravity or isotropic
BodyForceField::Kind body_force_kind_from_string(const std::string& s);

/// ρ f(y) on every point of a Simulation (current positions y = x + u).
class BodyForce final : public ExternalForce {
 public:
  /// @throws geom::InputError for a non-finite or negative magnitude
  explicit BodyForce(const BodyForceField& field);
  void add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) override;
  const BodyForceField& field() const { return field_; }

 private:
  BodyForceField field_;
};

}  // namespace pd
