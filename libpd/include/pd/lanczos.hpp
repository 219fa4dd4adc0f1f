#pragma once
/// @file lanczos.hpp
/// The largest eigenvalue of a symmetric operator, by the Lanczos iteration: what the
/// measured stable time step (SolverOptions::bond_step_bound, docs/solver.md §5) asks of the
/// bonds' stiffness.
#include <functional>
#include <span>
#include <vector>

namespace pd {

/// Options of largest_eigenvalue.
struct LanczosOptions {
  int min_iterations = 10;   ///< never fewer
  int max_iterations = 200;  ///< stop here, converged or not
  /// converged when the largest Ritz value changed by less than this (relative) over the last
  /// `check_every` iterations (the samples of docs/solver.md §5: 10–30 iterations)
  double tolerance = 1e-7;
  int check_every = 5;
};

/// What largest_eigenvalue found.
struct LanczosResult {
  double eigenvalue = 0;   ///< the largest Ritz value: λ_max from below
  int iterations = 0;      ///< operator applications
  bool converged = false;  ///< the tolerance was met, or the Krylov space became invariant
};

/// λ_max of an operator A that is self-adjoint in the inner product `dot`, by the Lanczos
/// iteration without reorthogonalisation: rounding then only repeats Ritz values, and the
/// largest one converges to λ_max from below (Paige 1976). Deterministic: the same calls in
/// the same order, so the same bits wherever `apply` and `dot` are.
/// @param[in] start  #n start vector, not A-orthogonal to the top eigenvector (a pseudo-random
///                   one is, almost surely); need not be normalised
/// @param[in] apply  apply(q, out): out = A q, both #n
/// @param[in] dot    dot(a, b): the inner product in which A is self-adjoint
/// @param[in] opt    iteration counts and tolerance
/// @return the largest Ritz value and how it was reached
/// @throws std::invalid_argument for a zero start vector
LanczosResult largest_eigenvalue(std::vector<double> start,
                                 const std::function<void(std::span<const double>, std::span<double>)>& apply,
                                 const std::function<double(std::span<const double>, std::span<const double>)>& dot,
                                 const LanczosOptions& opt = {});

/// The largest eigenvalue of the symmetric tridiagonal matrix with diagonal α and
/// off-diagonal β (#α − 1 entries used), by bisection on its Sturm sequence: to the last bits
/// of the Gershgorin interval, in a fixed number of halvings.
/// @param[in] alpha  #n diagonal
/// @param[in] beta   #n−1 (or more; the rest is ignored) off-diagonal
double tridiagonal_largest_eigenvalue(std::span<const double> alpha, std::span<const double> beta);

}  // namespace pd
