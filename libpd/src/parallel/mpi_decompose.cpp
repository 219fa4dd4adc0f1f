// The decomposition of a distributed run (mpi_detail.hpp, docs/mpi.md §1): the points in the
// serial run's order, cut by recursive coordinate bisection weighted by points × bonds
// (identical on every rank, no communication), the ghosts and the ghost plan.
#ifdef PDCGM_HAVE_MPI

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "geom/error.hpp"
#include "mpi_detail.hpp"
#include "pd/morton_order.hpp"

namespace pd::detail {

// Cell list over points for fixed-radius queries (cell edge = radius).
class Grid {
 public:
  Grid(std::span<const double> x, double radius) : x_(x), r_(radius) {
    const std::size_t N = x.size() / 3;
    for (int c = 0; c < 3; ++c) {
      lo_[c] = std::numeric_limits<double>::infinity();
      double hi = -lo_[c];
      for (std::size_t i = 0; i < N; ++i) {
        lo_[c] = std::min(lo_[c], x[3 * i + c]);
        hi = std::max(hi, x[3 * i + c]);
      }
      n_[c] = std::max<std::int64_t>(1, static_cast<std::int64_t>((hi - lo_[c]) / r_) + 1);
    }
    std::vector<std::uint64_t> cell(N);
    start_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]) + 1, 0);
    for (std::size_t i = 0; i < N; ++i) {
      cell[i] = cell_of(&x[3 * i]);
      ++start_[cell[i] + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    items_.resize(N);
    std::vector<std::uint64_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < N; ++i) items_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Calls f(j, |x_j − x_i|²) for every point j ≠ i with |x_j − x_i| ≤ radius until f returns
  // false.
  template <class F>
  void for_each_near(std::size_t i, F f) const {
    const double* p = &x_[3 * i];
    std::int64_t c[3];
    for (int d = 0; d < 3; ++d) c[d] = coord(p[d], d);
    for (std::int64_t a = std::max<std::int64_t>(0, c[0] - 1); a <= std::min(n_[0] - 1, c[0] + 1); ++a)
      for (std::int64_t b = std::max<std::int64_t>(0, c[1] - 1); b <= std::min(n_[1] - 1, c[1] + 1); ++b)
        for (std::int64_t e = std::max<std::int64_t>(0, c[2] - 1); e <= std::min(n_[2] - 1, c[2] + 1); ++e) {
          const std::uint64_t cell = static_cast<std::uint64_t>((a * n_[1] + b) * n_[2] + e);
          for (std::uint64_t k = start_[cell]; k < start_[cell + 1]; ++k) {
            const std::uint32_t j = items_[k];
            if (j == i) continue;
            const double d0 = x_[3 * j] - p[0], d1 = x_[3 * j + 1] - p[1], d2 = x_[3 * j + 2] - p[2];
            const double dist2 = d0 * d0 + d1 * d1 + d2 * d2;
            if (dist2 <= r_ * r_ && !f(j, dist2)) return;
          }
        }
  }

 private:
  std::int64_t coord(double v, int d) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((v - lo_[d]) / r_), 0, n_[d] - 1);
  }
  std::uint64_t cell_of(const double* p) const {
    return static_cast<std::uint64_t>((coord(p[0], 0) * n_[1] + coord(p[1], 1)) * n_[2] + coord(p[2], 2));
  }
  std::span<const double> x_;
  double r_;
  double lo_[3];
  std::int64_t n_[3];
  std::vector<std::uint64_t> start_;
  std::vector<std::uint32_t> items_;
};

namespace {

// Recursive coordinate bisection: splits `idx` across ranks [first, first + count) along the
// longest side of its bounding box, at the weight share of the lower half of the ranks.
// Deterministic (ties in the coordinate broken by the index), so every rank computes it alike.
void bisect(std::vector<std::uint32_t> idx, int first, int count, std::span<const double> x,
            std::span<const double> w, std::vector<int>& owner) {
  if (count == 1 || idx.size() <= 1) {
    for (std::uint32_t g : idx) owner[g] = first;
    return;
  }
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = std::numeric_limits<double>::infinity();
    hi[c] = -lo[c];
  }
  for (std::uint32_t g : idx)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], x[3 * g + c]);
      hi[c] = std::max(hi[c], x[3 * g + c]);
    }
  int axis = 0;
  for (int c = 1; c < 3; ++c)
    if (hi[c] - lo[c] > hi[axis] - lo[axis]) axis = c;
  std::sort(idx.begin(), idx.end(), [&](std::uint32_t a, std::uint32_t b) {
    const double xa = x[3 * a + axis], xb = x[3 * b + axis];
    return xa != xb ? xa < xb : a < b;
  });
  const int lower = count / 2;
  double total = 0;
  for (std::uint32_t g : idx) total += w[g];
  const double target = total * lower / count;
  double acc = 0;
  std::size_t split = 0;
  while (split < idx.size() && acc + 0.5 * w[idx[split]] < target) acc += w[idx[split++]];
  split = std::clamp<std::size_t>(split, 1, idx.size() - 1);
  std::vector<std::uint32_t> right(idx.begin() + static_cast<std::ptrdiff_t>(split), idx.end());
  idx.resize(split);
  bisect(std::move(idx), first, lower, x, w, owner);
  bisect(std::move(right), first + lower, count - lower, x, w, owner);
}

}  // namespace

MpiRun::MpiRun(const Model& model, const SolverOptions& solver, const ContactOptions* contact)
    : model_(model), solver_(solver) {
  sub_ = std::make_shared<MpiSubdomain>();
  MpiSubdomain& s = *sub_;
  MPI_Comm_rank(MPI_COMM_WORLD, &s.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &s.size_);
  s.n_global_ = model.points.size();
  std::vector<double> xg;
  const double h_max = global_order(xg);
  const GhostLayer layer = ghost_layer(contact, h_max);
  s.depth_ = layer.radius;
  s.ghost_rows_ = contact != nullptr;
  const Grid grid(xg, layer.radius);
  decompose(xg, grid, layer.delta);
  local_points(grid);
  plan_ghosts();
  build_local_model();
}

double MpiRun::global_order(std::vector<double>& xg) {
  const Model& model = model_;
  const SolverOptions& solver = solver_;
  MpiSubdomain& s = *sub_;
  const std::size_t N = model.points.size();
  // The serial run's internal order (Simulation: Morton unless reorder_points is off).
  if (solver.reorder_points) {
    order_ = morton_order(model.points.x);
  } else {
    order_.resize(N);
    std::iota(order_.begin(), order_.end(), 0u);
  }
  xg.assign(3 * N, 0.0);
  double h_max = 0;
  for (std::size_t g = 0; g < N; ++g) {
    for (int c = 0; c < 3; ++c) xg[3 * g + c] = model.points.x[3 * order_[g] + c];
    h_max = std::max(h_max, std::cbrt(model.points.volume[order_[g]]));
  }
  for (int c = 0; c < 3; ++c) {
    double lo = xg[c], hi = xg[c];
    for (std::size_t g = 0; g < N; ++g) {
      lo = std::min(lo, xg[3 * g + c]);
      hi = std::max(hi, xg[3 * g + c]);
    }
    s.centre_[c] = 0.5 * (lo + hi);
  }
  return h_max;
}

GhostLayer MpiRun::ghost_layer(const ContactOptions* contact, double h_max) const {
  const Model& model = model_;
  const SolverOptions& solver = solver_;
  // The bond search radius of build_bonds: a ghost layer this deep makes every owned row
  // complete.
  double delta = solver.horizon;
  if (delta == 0)
    for (std::size_t b = 0; b < model.bodies.size() && delta == 0; ++b)
      delta = model.materials[static_cast<std::size_t>(model.bodies.material[b])].horizon;
  if (!(delta > 0)) throw geom::InputError("pdsolve under MPI: no positive horizon in the model");
  // (padded by a relative 1e-9: a ghost too many costs nothing, one too few breaks a row)
  double radius = (solver.partial_volumes ? delta + 0.5 * h_max : delta) * (1 + 1e-9);
  if (contact) {
    // The contact of an owned point reads the points within its reach (candidates of the
    // search, docs/contact.md §1); the margin beyond it is what the points may move relative
    // to each other before the ghosts no longer cover it (ContactForce checks).
    // (the model's radii bound the touch-free ones the contact will use)
    const ContactScales sc =
        contact_scales(*contact, model.points.volume, model.points.radius, model.points.surface);
    radius = std::max(radius, sc.reach() + h_max);
  }
  return {delta, radius};
}

void MpiRun::decompose(std::span<const double> xg, const Grid& grid, double delta) {
  const Model& model = model_;
  const SolverOptions& solver = solver_;
  MpiSubdomain& s = *sub_;
  const std::size_t N = model.points.size();
  // Weights: points × bonds, i.e. 1 + the bonds the point will have by the rules of
  // build_bonds (same body or a bondable pair, within the cutoff), before the Embree filter.
  std::vector<int> body(N);
  std::vector<double> spacing(N);
  for (std::size_t g = 0; g < N; ++g) {
    body[g] = model.points.body[order_[g]];
    spacing[g] = std::cbrt(model.points.volume[order_[g]]);
  }
  std::vector<std::uint64_t> bondable;
  if (model.sample) {
    const auto& bp = model.sample->bondable_pairs;
    for (std::size_t p = 0; p + 1 < bp.size(); p += 2) {
      const auto a = static_cast<std::uint64_t>(std::min(bp[p], bp[p + 1]));
      const auto b = static_cast<std::uint64_t>(std::max(bp[p], bp[p + 1]));
      bondable.push_back(a << 32 | b);
    }
  }
  std::sort(bondable.begin(), bondable.end());
  std::vector<double> w(N);
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::size_t g = 0; g < N; ++g) {
    std::size_t n = 0;
    grid.for_each_near(g, [&](std::uint32_t j, double d2) {
      const double cut = solver.partial_volumes ? delta + 0.25 * (spacing[g] + spacing[j]) : delta;
      if (d2 > cut * cut) return true;
      if (body[j] != body[g]) {
        const auto a = static_cast<std::uint64_t>(std::min(body[g], body[j]));
        const auto b = static_cast<std::uint64_t>(std::max(body[g], body[j]));
        if (!std::binary_search(bondable.begin(), bondable.end(), a << 32 | b)) return true;
      }
      ++n;
      return true;
    });
    w[g] = 1.0 + static_cast<double>(n);
  }
  owner_.assign(N, 0);
  std::vector<std::uint32_t> all(N);
  std::iota(all.begin(), all.end(), 0u);
  bisect(std::move(all), 0, s.size_, xg, w, owner_);
}

void MpiRun::local_points(const Grid& grid) {
  MpiSubdomain& s = *sub_;
  const std::size_t N = model_.points.size();
  // Local points: owned, and ghosts within the radius of an owned point.
  std::vector<std::uint8_t> local(N, 0);
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::size_t g = 0; g < N; ++g) {
    if (owner_[g] == s.rank_) {
      local[g] = 1;
      continue;
    }
    grid.for_each_near(g, [&](std::uint32_t j, double) {
      if (owner_[j] == s.rank_) local[g] = 1;
      return local[g] == 0;
    });
  }
  s.owned_count_.assign(static_cast<std::size_t>(s.size_), 0);
  for (std::size_t g = 0; g < N; ++g) {
    s.owned_count_[static_cast<std::size_t>(owner_[g])] += 1;
    if (!local[g]) continue;
    s.owned_.push_back(owner_[g] == s.rank_ ? 1 : 0);
    s.global_.push_back(static_cast<std::uint32_t>(g));
  }
  s.owned_displ_.assign(static_cast<std::size_t>(s.size_), 0);
  for (int r = 1; r < s.size_; ++r)
    s.owned_displ_[static_cast<std::size_t>(r)] =
        s.owned_displ_[static_cast<std::size_t>(r - 1)] + s.owned_count_[static_cast<std::size_t>(r - 1)];
  s.rank_major_.resize(N);
  {
    std::vector<int> fill(s.owned_displ_);
    for (std::size_t g = 0; g < N; ++g)
      s.rank_major_[static_cast<std::size_t>(fill[static_cast<std::size_t>(owner_[g])]++)] =
          static_cast<std::uint32_t>(g);
  }
  const std::size_t n = s.global_.size();
  for (std::size_t k = 0; k < n; ++k)
    if (s.owned_[k]) s.owned_local_.push_back(static_cast<std::uint32_t>(k));
}

void MpiRun::plan_ghosts() {
  MpiSubdomain& s = *sub_;
  const std::size_t n = s.global_.size();
  // Ghost plan: ask each owner for its points among our ghosts.
  const auto R = static_cast<std::size_t>(s.size_);
  std::vector<std::vector<std::uint32_t>> want(R), want_local(R);
  for (std::size_t k = 0; k < n; ++k)
    if (!s.owned_[k]) {
      const auto q = static_cast<std::size_t>(owner_[s.global_[k]]);
      want[q].push_back(s.global_[k]);
      want_local[q].push_back(static_cast<std::uint32_t>(k));
    }
  std::vector<int> nwant(R), nasked(R), sd(R, 0), rd(R, 0);
  for (std::size_t q = 0; q < R; ++q) nwant[q] = static_cast<int>(want[q].size());
  MPI_Alltoall(nwant.data(), 1, MPI_INT, nasked.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<std::uint32_t> flat_want, flat_asked;
  for (std::size_t q = 0; q < R; ++q) {
    sd[q] = static_cast<int>(flat_want.size());
    flat_want.insert(flat_want.end(), want[q].begin(), want[q].end());
  }
  int total = 0;
  for (std::size_t q = 0; q < R; ++q) {
    rd[q] = total;
    total += nasked[q];
  }
  flat_asked.resize(static_cast<std::size_t>(total));
  MPI_Alltoallv(flat_want.data(), nwant.data(), sd.data(), MPI_UINT32_T, flat_asked.data(), nasked.data(),
                rd.data(), MPI_UINT32_T, MPI_COMM_WORLD);
  for (std::size_t q = 0; q < R; ++q) {
    if (nwant[q] == 0 && nasked[q] == 0) continue;
    s.peers_.push_back(static_cast<int>(q));
    s.recv_.push_back(want_local[q]);
    std::vector<std::uint32_t> to_send;
    for (int k = 0; k < nasked[q]; ++k) {
      const std::uint32_t g = flat_asked[static_cast<std::size_t>(rd[q] + k)];
      to_send.push_back(local_index(g));
    }
    s.send_.push_back(std::move(to_send));
  }
  s.owner_peer_.assign(n, -1);
  for (std::size_t p = 0; p < s.peers_.size(); ++p)
    for (std::uint32_t k : s.recv_[p]) s.owner_peer_[k] = static_cast<int>(p);
  s.sbuf_.resize(s.peers_.size());
  s.rbuf_.resize(s.peers_.size());
}

void MpiRun::build_local_model() {
  const Model& model = model_;
  const MpiSubdomain& s = *sub_;
  const std::size_t n = s.global_.size();
  // The local model: the same bodies, materials and sample; the local points.
  local_.info = model.info;
  local_.bodies = model.bodies;
  local_.materials = model.materials;
  local_.sample = model.sample;
  Points& lp = local_.points;
  model_index_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order_[s.global_[k]];
    model_index_[k] = static_cast<std::uint32_t>(i);
    for (int c = 0; c < 3; ++c) {
      lp.x.push_back(model.points.x[3 * i + c]);
      lp.normal.push_back(model.points.normal[3 * i + c]);
    }
    lp.volume.push_back(model.points.volume[i]);
    lp.radius.push_back(model.points.radius[i]);
    lp.body.push_back(model.points.body[i]);
    lp.surface.push_back(model.points.surface[i]);
  }
}

}  // namespace pd::detail

#endif
