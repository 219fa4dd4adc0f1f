#include "pd/bonds.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>

#include "geom/error.hpp"
#include "pd/neighbors.hpp"
#include "format_number.hpp"

namespace pd {

namespace {

using detail::num;

const char* kind_name(BodyKind k) {
  switch (k) {
    case BodyKind::rock: return "rock";
    case BodyKind::cement: return "cement";
    case BodyKind::platen: return "platen";
  }
  return "?";
}

std::uint64_t pair_key(std::uint64_t a, std::uint64_t b) {
  return a < b ? (a << 32 | b) : (b << 32 | a);
}

}  // namespace

Bonds build_bonds(const BondInput& in, const BondOptions& opt, const BondFilter& allow) {
  const std::size_t N = in.volume.size();
  const std::size_t B = in.body_kind.size();
  if (in.x.size() != 3 * N || in.body.size() != N)
    throw geom::InputError("build_bonds: " + std::to_string(in.x.size() / 3) + " positions, " +
                           std::to_string(N) + " volumes and " + std::to_string(in.body.size()) +
                           " body indices: give one of each per point");
  const double delta = opt.horizon;
  if (!(delta > 0) || !std::isfinite(delta))
    throw geom::InputError("build_bonds: horizon " + num(delta) +
                           " m must be positive and finite (the paper uses 0.01 m)");
  for (std::size_t b = 0; b < B; ++b) {
    const int k = static_cast<int>(in.body_kind[b]);
    if (k < 0 || k > 2)
      throw geom::InputError("build_bonds: body " + std::to_string(b) + " has kind " +
                             std::to_string(k) + " (expected 0 rock, 1 cement, 2 platen)");
  }
  std::vector<double> spacing(N);  // h_i = V_i^(1/3), DESIGN §3.1
  double h_max = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double V = in.volume[i];
    if (!(V > 0) || !std::isfinite(V))
      throw geom::InputError("build_bonds: point " + std::to_string(i) + " has volume " + num(V) +
                             " m³; volumes must be positive and finite");
    if (in.body[i] < 0 || static_cast<std::size_t>(in.body[i]) >= B)
      throw geom::InputError("build_bonds: point " + std::to_string(i) + " belongs to body " +
                             std::to_string(in.body[i]) + " but there are " + std::to_string(B) +
                             " bodies");
    spacing[i] = std::cbrt(V);
    if (!(delta > spacing[i]))
      throw geom::InputError("build_bonds: horizon " + num(delta) +
                             " m is not larger than the point spacing " + num(spacing[i]) +
                             " m (point " + std::to_string(i) +
                             "); PD needs several points per horizon: use δ ≈ 3 × spacing");
    h_max = std::max(h_max, spacing[i]);
  }
  if (in.bondable_pairs.size() % 2 != 0)
    throw geom::InputError("build_bonds: bondable pairs have " +
                           std::to_string(in.bondable_pairs.size()) + " entries, not #P×2");
  std::unordered_set<std::uint64_t> bondable;
  for (std::size_t p = 0; p < in.bondable_pairs.size(); p += 2) {
    const int a = in.bondable_pairs[p], b = in.bondable_pairs[p + 1];
    const std::string which = "bondable pair " + std::to_string(p / 2) + " (" +
                              std::to_string(a) + ", " + std::to_string(b) + ")";
    if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= B || static_cast<std::size_t>(b) >= B)
      throw geom::InputError("build_bonds: " + which + " names a body outside 0.." +
                             std::to_string(B - 1));
    if (a == b)
      throw geom::InputError("build_bonds: " + which +
                             " names one body twice; points of one body always bond");
    const BodyKind ka = in.body_kind[a], kb = in.body_kind[b];
    if (ka == BodyKind::platen || kb == BodyKind::platen || (ka == BodyKind::rock && kb == BodyKind::rock))
      throw geom::InputError("build_bonds: " + which + " joins a " + kind_name(ka) + " and a " +
                             kind_name(kb) +
                             " body; only rock–cement and cement–cement bodies bond (DESIGN §3.3), "
                             "the others interact by contact");
    bondable.insert(pair_key(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b)));
  }

  // DESIGN §3.3. Same body: bonded within the horizon. Different bodies: only bondable pairs
  // (which excludes rock–rock and platens), and only if the caller's veto lets it through.
  const bool partial = opt.partial_volumes;
  auto cutoff = [&](std::size_t i, std::size_t j) {
    return partial ? delta + 0.25 * (spacing[i] + spacing[j]) : delta;
  };
  bool coincident = false;
  std::size_t coincident_i = 0, coincident_j = 0;
  const PairFilter keep = [&](std::uint32_t i, std::uint32_t j, double dist) {
    // β reaches 0 at the partial-volume cutoff: such a neighbour carries no weight.
    if (partial ? dist >= cutoff(i, j) : dist > delta) return false;
    const int bi = in.body[i], bj = in.body[j];
    if (bi != bj && !bondable.count(pair_key(static_cast<std::uint64_t>(bi), static_cast<std::uint64_t>(bj))))
      return false;
    if (dist == 0) {
#pragma omp critical(pd_build_bonds_coincident)
      if (!coincident) {
        coincident = true;
        coincident_i = i;
        coincident_j = j;
      }
      return false;
    }
    return !allow || allow(i, j);
  };
  NeighborList nl = find_neighbors(in.x, partial ? delta + 0.5 * h_max : delta, keep);
  if (coincident)
    throw geom::InputError("build_bonds: points " + std::to_string(coincident_i) + " and " +
                           std::to_string(coincident_j) +
                           " coincide; remove duplicate points from the model");

  Bonds bonds;
  bonds.offset = std::move(nl.offset);
  bonds.neighbor = std::move(nl.neighbor);
  const std::size_t nb = bonds.neighbor.size();
  bonds.xi_len.resize(nb);
  bonds.weight.resize(nb);
  bonds.type.assign(nb, 1);
  bonds.intact_count.resize(N);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    bonds.intact_count[i] = static_cast<std::uint32_t>(bonds.offset[i + 1] - bonds.offset[i]);
    for (std::uint64_t k = bonds.offset[i]; k < bonds.offset[i + 1]; ++k) {
      const std::size_t j = bonds.neighbor[k];
      const double d0 = in.x[3 * j] - in.x[3 * i], d1 = in.x[3 * j + 1] - in.x[3 * i + 1],
                   d2 = in.x[3 * j + 2] - in.x[3 * i + 2];
      const double len = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
      double beta = 1;  // partial-volume fraction, DESIGN §3.1
      if (partial) {
        const double h = 0.5 * (spacing[i] + spacing[j]);
        beta = std::min(1.0, (delta + 0.5 * h - len) / h);
      }
      bonds.xi_len[k] = static_cast<float>(len);
      bonds.weight[k] = static_cast<float>(influence(opt.influence, len, delta) * beta * in.volume[j]);
    }
  }
  return bonds;
}

}  // namespace pd
