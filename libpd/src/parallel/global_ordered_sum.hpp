#pragma once
/// @file global_ordered_sum.hpp (private)
/// Sums over the points in one fixed order, whatever the thread count (ordered_sum) and,
/// for a distributed run, whatever the rank count (global_ordered_sums): the determinism of
/// docs/STYLE.md and docs/mpi.md, written once for the energies, the model's mass and the
/// dynamic relaxation's residual.
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "parallel.hpp"
#include "pd/subdomain.hpp"

namespace pd::detail {

/// Chunk length of ordered_sum (points).
inline constexpr std::size_t kOrderedSumChunk = 4096;

/// Σ term(i) for i < n in a fixed order whatever the thread count: fixed chunks summed in
/// parallel, then the chunk sums in sequence.
template <class F>
double ordered_sum(std::size_t n, F term) {
  const std::size_t nchunk = (n + kOrderedSumChunk - 1) / kOrderedSumChunk;
  std::vector<double> partial(nchunk, 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelMinPoints)
  for (std::size_t c = 0; c < nchunk; ++c) {
    double s = 0;
    for (std::size_t i = c * kOrderedSumChunk; i < std::min(n, (c + 1) * kOrderedSumChunk); ++i) s += term(i);
    partial[c] = s;
  }
  double total = 0;
  for (double s : partial) total += s;
  return total;
}

/// One per-point input array of a global_ordered_sums term.
struct SumInput {
  std::span<const double> local;  ///< #N×C this process's values, internal (local) order
  int components = 1;             ///< C values per point
  /// Distributed only: the array already gathered on rank 0 (#N_global×C, as
  /// Subdomain::gather_owned returns it), e.g. a constant gathered once; null: gathered here.
  const std::vector<double>* gathered = nullptr;
};

/// sums[w] = Σ_i term(x, i, w) for w < #sums over the points of the run, in the global
/// internal order. A distributed run gathers the inputs on rank 0, which sums them with the
/// very code a single process runs (one instantiation of ordered_sum: the same rounding and
/// FMA contraction), and broadcasts the sums.
/// @param[in]  sub     the run's subdomain, or null for a single process
/// @param[in]  inputs  #K per-point arrays the term reads
/// @param[in]  term    double(const std::array<const double*, K>& x, std::size_t i, int w):
///                     the w-th term of point i, whose k-th input row is x[k] + C_k·i
/// @param[out] sums    #S the sums, the same on every rank (collective under MPI)
template <std::size_t K, class Term>
void global_ordered_sums(Subdomain* sub, const std::array<SumInput, K>& inputs, Term term, std::span<double> sums) {
  std::array<const double*, K> x{};
  std::array<std::vector<double>, K> gathered;
  std::size_t n = inputs[0].local.size() / static_cast<std::size_t>(inputs[0].components);
  for (std::size_t k = 0; k < K; ++k) {
    x[k] = inputs[k].local.data();
    if (!sub) continue;
    if (!inputs[k].gathered) gathered[k] = sub->gather_owned(inputs[k].local, inputs[k].components);
    const std::vector<double>& all = inputs[k].gathered ? *inputs[k].gathered : gathered[k];
    x[k] = all.data();
    if (k == 0) n = all.size() / static_cast<std::size_t>(inputs[0].components);
  }
  for (std::size_t w = 0; w < sums.size(); ++w) {
    const int which = static_cast<int>(w);
    sums[w] = !sub || sub->rank() == 0 ? ordered_sum(n, [&](std::size_t i) { return term(x, i, which); }) : 0.0;
  }
  if (sub) sub->broadcast(sums);
}

/// global_ordered_sums of a single term: Σ_i term(x, i) [the term's unit].
template <std::size_t K, class Term>
double global_ordered_sum(Subdomain* sub, const std::array<SumInput, K>& inputs, Term term) {
  double total = 0;
  global_ordered_sums(sub, inputs, [&](const std::array<const double*, K>& x, std::size_t i, int) { return term(x, i); },
                      {&total, 1});
  return total;
}

}  // namespace pd::detail
