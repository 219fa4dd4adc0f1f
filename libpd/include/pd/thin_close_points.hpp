#pragma once
/// @file thin_close_points.hpp
/// Removes points that lie too close to a point of another body (docs/cement.md, "Interface
/// points").
///
/// Why: points of two bodies that nearly coincide — lattice points of two rocks touching in
/// a packing, at depths of 0.1 h below their surfaces — make a contact pair (DESIGN §3.4)
/// whose terms V_j/|y_k − y_j| and overlap ratio (R − d)/d blow up: the sample either starts
/// in violent contact or needs a time step 10–100× smaller than the PD one. A gap of ≈ h/2
/// between the point sets of different bodies keeps both bounded, as a lattice keeps it
/// inside one body.
#include <cstddef>

#include "pd/model.hpp"

namespace pd {

/// For every pair of points of different bodies closer than `gap`, removes the point of the
/// higher body index (in a sample: cement before rock, the later rock of two), and scales
/// the volumes of the body's other points (and its volume_correction) so that the body's
/// volume, hence its mass, is kept. Decisions use the input point set, so they do not depend
/// on order or threads. A body never loses all its points: if every point of a body would
/// go, it keeps them all.
/// @param[in,out] m    model; points and bodies.volume_correction change
/// @param[in]     gap  least distance between points of different bodies [m], ≥ 0 (0: none)
/// @return the number of points removed
/// @throws geom::InputError for a negative or non-finite gap
std::size_t thin_close_points(Model& m, double gap);

}  // namespace pd
