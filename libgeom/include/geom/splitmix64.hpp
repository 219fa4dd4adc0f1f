#pragma once
/// @file splitmix64.hpp
/// SplitMix64 (Steele, Lea & Flood 2014): a bijective 64-bit mixer, so distinct (seed, i)
/// give unrelated, reproducible seeds for std::mt19937_64 streams (rockgen, cement).
#include <cstdint>

namespace geom {

/// The SplitMix64 output for state x (one step of the generator).
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace geom
