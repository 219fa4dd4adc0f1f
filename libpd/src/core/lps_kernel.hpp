#pragma once
/// @file lps_kernel.hpp (private)
/// The bond passes of the two material models (DESIGN.md §3.1): plain LPS and the
/// affine-consistent LPS of surface_correction.hpp, over all points with OpenMP. Each point
/// gathers over its own row only (no atomics, no writes to other points), so results do not
/// depend on the number of threads.
#include <cstdint>
#include <functional>
#include <span>

#include "pd/bonds.hpp"

namespace pd::detail {

/// What the bond loops read of a neighbour's configuration, one record per point (32 B in
/// float, 64 B in double): reference position relative to the model's centre, displacement.
/// Pass 1 only reads these; the coefficients it writes live in separate arrays, so that no
/// thread writes a cache line another thread is reading.
template <class Real>
struct alignas(8 * sizeof(Real)) PointRecord {
  Real x[3];
  Real u[3];
  Real pad[2];  ///< plain LPS: the point's a, b during force_pass (else unused)
};

/// LPS force-state coefficients a, b of lps::ForceCoefficients (t = a|ξ| + b e per unit
/// weight), written by pass 1, gathered by pass 2.
template <class Real>
struct alignas(2 * sizeof(Real)) LpsCoefficients {
  Real a;
  Real b;
};

/// The affine-consistent model's coefficients: t = ξᵀTξ/|ξ| + b e per unit weight, the
/// point's symmetric T stored as the coefficients of (ξ₁², ξ₂², ξ₃², ξ₂ξ₃, ξ₁ξ₃, ξ₁ξ₂), i.e.
/// (T₁₁, T₂₂, T₃₃, 2T₂₃, 2T₁₃, 2T₁₂).
template <class Real>
struct alignas(8 * sizeof(Real)) AffineCoefficients {
  Real t[6];
  Real b;
  Real pad;
};

/// Bond breaking of DESIGN §3.2: a bond of type t breaks when e > s_c(t)·|ξ|.
struct BreakRule {
  bool enabled = false;
  double min_critical_stretch = 0;          ///< smallest s_c over all types (quick screen)
  const double* critical_stretch = nullptr;  ///< by type; +∞ for unbreakable bonds
};

/// Called for each point right after its pass-1 row, on the thread that did the row, with
/// the row's sum(s): it turns them into the point's own force-state coefficients (no barrier
/// between the two). It may write only point i's data.
using RowFinish = std::function<void(std::size_t i, const double* sums)>;

/// LPS pass 1: for every point the sum Σ ω|ξ| e V' [m⁴] over its intact bonds, after
/// breaking the bonds stretched past s_c (moved behind the intact ones, row kept canonical),
/// handed to `finish` (one value).
/// @return directed bonds broken in this pass
template <class Real>
std::uint64_t dilatation_pass(const PointRecord<Real>* rec, Bonds& bonds, const BreakRule& rule,
                              const RowFinish& finish, bool vectorize);

/// Affine model pass 1: for every point the moments Σ (ω V' e/|ξ|) ξ_a ξ_b [m⁴] over its
/// intact bonds, in the order (11, 22, 33, 23, 13, 12), after breaking as in
/// dilatation_pass, handed to `finish` (six values).
template <class Real>
std::uint64_t moment_pass(const PointRecord<Real>* rec, Bonds& bonds, const BreakRule& rule,
                          const RowFinish& finish, bool vectorize);

/// The optional second output of force_pass: each point's energy residual, what
/// lps_residual_pass (LPS) or affine_residual_pass (affine) would give, summed over the same
/// bonds in the same order with the same operations, hence equal to it bit for bit. A step
/// whose strain energy is recorded then needs no bond pass of its own (issue #22).
struct ResidualSums {
  std::span<const double> state;  ///< θ (#N, LPS) or the reference strain E (#N×6, affine)
  std::span<double> out;          ///< #N output; empty: no residual wanted
};

/// Pass 2: internal force density f_i = Σ_j weight (t_i + t_j) M over intact bonds, #N×3
/// [N/m³]; with a non-empty `residual.out` also the energy residuals (ResidualSums).
/// Plain LPS first copies each point's a, b into its record's pad (#N records), where the
/// row loop's loads of the neighbours' records fetch them.
template <class Real>
void force_pass(PointRecord<Real>* rec, const LpsCoefficients<Real>* coef, const Bonds& bonds,
                std::span<double> f, bool vectorize, const ResidualSums& residual = {});
template <class Real>
void force_pass(const PointRecord<Real>* rec, const AffineCoefficients<Real>* coef, const Bonds& bonds,
                std::span<double> f, bool vectorize, const ResidualSums& residual = {});

/// LPS: Σ ω (e^d)² V', e^d = e − θ|ξ|/3, over intact bonds for every point (#N), θ given.
template <class Real>
void lps_residual_pass(const PointRecord<Real>* rec, const Bonds& bonds, std::span<const double> theta,
                       std::span<double> out, bool vectorize);
/// Affine model: Σ ω (e − ξᵀEξ/|ξ|)² V' over intact bonds for every point, with the point's
/// reference strain E (#N×6, the coefficient layout of AffineCoefficients::t).
template <class Real>
void affine_residual_pass(const PointRecord<Real>* rec, const Bonds& bonds, std::span<const double> strain,
                   std::span<double> out, bool vectorize);

/// Puts row i back in canonical order (intact ascending in j, then broken ascending in j) after
/// the bonds at positions `broken` (row-relative, within the intact part) broke.
void break_bonds_in_row(Bonds& bonds, std::size_t i, std::span<const std::uint32_t> broken);

}  // namespace pd::detail
