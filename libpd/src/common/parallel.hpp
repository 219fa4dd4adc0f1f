#pragma once
/// @file parallel.hpp (private)
/// When a loop is worth the OpenMP threads. Below these sizes a loop runs on the calling
/// thread: a parallel region costs microseconds on an idle machine and much more on a loaded
/// one (a preempted thread stalls the barrier), more than a small loop's work. Results do not
/// depend on it (every loop writes per-point results or reduces in a fixed order).
#include <cstddef>

namespace pd::detail {

inline constexpr std::size_t kParallelMinPoints = 4096;   ///< for O(N) loops over points
inline constexpr std::size_t kParallelMinBonds = 65536;   ///< for loops over all bonds

}  // namespace pd::detail
