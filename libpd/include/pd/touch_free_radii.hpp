#pragma once
/// @file touch_free_radii.hpp
/// Contact radii that make the reference configuration free of contact (docs/contact.md §6).
///
/// Why: a packing comes from another contact model (the rigid `pack`, its own contact balls)
/// or from geometry, and lattice points carry r = h/2 whatever their depth below the surface,
/// so surface points of two touching bodies — or of a rock and the cement bonded to it — can
/// lie much closer than r_i + r_j. The touch-aware contact (DESIGN §3.4) would start with
/// overlap ratios Δ = (r_i + r_j − d)/d of order 1–10, forces ~10⁶× the loads, and the sample
/// explodes in the first step (measured on a rigid-packed lattice sample: 2,657 bonds broken
/// at step 1, platen stress 10¹³ MPa). The sample is stress-free when it is built, so a pair
/// that is closer than touching at the reference touches only when it comes closer still.
#include <cstdint>
#include <span>
#include <vector>

namespace pd {

/// The radius each point uses in the contact: r_i, reduced to d_ij/2 for every surface point j
/// of another body that is closer than r_i + r_j at the reference (d_ij = |x_j − x_i|), and
/// never below `floor` × r_i (coincident points would otherwise get a zero radius).
/// @param[in] x        #N×3 reference positions [m]
/// @param[in] radius   #N point radii r [m], > 0
/// @param[in] body     #N body index
/// @param[in] surface  #N 1 for a surface point (only those take part in contact)
/// @param[in] floor    smallest radius as a fraction of r_i, in (0, 1]
/// @return #N contact radii, ≤ radius; the same on any number of threads
std::vector<double> touch_free_radii(std::span<const double> x, std::span<const double> radius,
                                     std::span<const int> body, std::span<const std::uint8_t> surface,
                                     double floor = 0.01);

}  // namespace pd
