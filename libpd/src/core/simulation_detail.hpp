#pragma once
/// @file simulation_detail.hpp (private)
/// Pieces of the Simulation that a distributed run (mpi_run.cpp) also needs on the whole
/// model: the bond types and the topology hash, so that both compute them the same way (the
/// ordered sums are in global_ordered_sum.hpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "global_ordered_sum.hpp"
#include "pd/bonds.hpp"
#include "pd/model.hpp"
#include "pd/simulation.hpp"

namespace pd::detail {

/// Sets bonds.type (DESIGN §3.2, §3.3): one type per (material, material, same body /
/// rock–cement / other) combination, numbered by first appearance in row order.
/// @param[in,out] bonds     CSR bonds; their `type` is written
/// @param[in]     body      #N body of each point
/// @param[in]     material  #N material of each point
/// @return critical stretch by type (index 0 unused, +∞ unbreakable)
/// @throws geom::InputError for more than 255 types
std::vector<double> assign_bond_types(Bonds& bonds, std::span<const int> body, std::span<const int> material,
                                      std::span<const BodyKind> body_kind, std::span<const Material> materials,
                                      const SolverOptions& opt);

/// Hash of the point order, the reference bonds and the model options (SolverSnapshot).
std::uint64_t topology_hash(std::span<const std::uint32_t> input_index, const Bonds& bonds,
                            const SolverOptions& opt, std::span<const double> critical_stretch);

}  // namespace pd::detail
