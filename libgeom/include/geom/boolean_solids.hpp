#pragma once
/// @file boolean_solids.hpp
#include <vector>

#include "geom/mesh.hpp"

namespace geom {

/// Splits a closed multi-shell surface (a Boolean result) into solids: shells are the
/// edge-connected components of its faces; a shell with positive enclosed volume bounds a
/// solid, one with negative volume is a cavity (e.g. a rock wholly inside the cement) and
/// goes with the smallest positive shell that contains it (ray-parity test of one of its
/// vertices). Solids come in the order of their first face in `mesh`.
/// @param[in] mesh closed, outward-oriented surface [m], shells disjoint
/// @return #S solids, each a closed surface of one outer shell and its cavities
/// @throws std::runtime_error for a cavity that lies in no solid (not a valid solid surface)
std::vector<Mesh> split_solids(const Mesh& mesh);

}  // namespace geom
