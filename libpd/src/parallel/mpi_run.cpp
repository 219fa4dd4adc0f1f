// Over 500 lines: MpiSubdomain and MpiRun share the gather layouts and grid of this file; split pending.
// MPI side of pdsolve (docs/mpi.md): the session, the decomposition (recursive coordinate
// bisection weighted by points × bonds), the ghost exchange and the gathers that make a run
// on R ranks reproduce the serial run bit for bit. Compiled without MPI, it provides a
// single-rank session and no distributed run.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>

#include "distributed_run.hpp"
#include "geom/error.hpp"
#include "pd/morton_order.hpp"
#include "pd/mpi_session.hpp"
#include "simulation_detail.hpp"
#include "wall_timer.hpp"

#ifdef PDCGM_HAVE_MPI
#include <mpi.h>
#endif

namespace pd {

#ifdef PDCGM_HAVE_MPI

bool MpiSession::available() { return true; }

MpiSession::MpiSession(int& argc, char**& argv) {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (!launched) return;
  int provided = 0;
  // Funneled: only the main thread calls MPI, OpenMP threads compute inside each rank.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  started_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (started_ && !finalized) MPI_Finalize();
}

void MpiSession::finish(int status) {
  if (started_ && status != 0 && size_ > 1) MPI_Abort(MPI_COMM_WORLD, status);
}

namespace detail {

bool mpi_active() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}
int mpi_world_size() {
  int s = 1;
  if (mpi_active()) MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}
int mpi_world_rank() {
  int r = 0;
  if (mpi_active()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

namespace {

// An exchange's wall time, added to the rank's communication time.
using CommTimer = detail::PhaseTimer;

// The layout of an MPI_Gatherv to rank 0: every rank's count, the displacements and their
// total (both zero on the other ranks).
struct GatherLayout {
  std::vector<int> counts, displs;
  std::size_t total = 0;
};
GatherLayout gather_layout(int mine, int ranks, bool root) {
  GatherLayout g;
  g.counts.assign(static_cast<std::size_t>(ranks), 0);
  g.displs.assign(static_cast<std::size_t>(ranks), 0);
  MPI_Gather(&mine, 1, MPI_INT, g.counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (root)
    for (std::size_t r = 0; r < g.counts.size(); ++r) {
      g.displs[r] = static_cast<int>(g.total);
      g.total += static_cast<std::size_t>(g.counts[r]);
    }
  return g;
}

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

class MpiSubdomain final : public Subdomain {
 public:
  int rank_ = 0, size_ = 1;
  std::vector<std::uint8_t> owned_;
  std::vector<std::uint32_t> global_;
  double centre_[3] = {0, 0, 0};
  std::size_t n_global_ = 0;
  std::vector<std::uint32_t> owned_local_;  // local indices of the owned points (ascending)
  std::vector<int> owned_count_;            // #ranks owned points per rank
  std::vector<int> owned_displ_;            // #ranks
  std::vector<std::uint32_t> rank_major_;   // #N global index of each point, rank by rank
  std::vector<int> peers_;
  std::vector<std::vector<std::uint32_t>> send_, recv_;  // per peer: local indices
  std::vector<std::vector<unsigned char>> sbuf_, rbuf_;
  std::vector<int> owner_peer_;             // #N peer owning each local point, −1: owned
  bool ghost_rows_ = false;
  double depth_ = 0;
  double comm_time_ = 0;
  std::uint64_t messages_ = 0, bytes_ = 0;

  int rank() const override { return rank_; }
  int ranks() const override { return size_; }
  std::span<const std::uint8_t> owned() const override { return owned_; }
  std::span<const std::uint32_t> global_index() const override { return global_; }
  const double* centre() const override { return centre_; }

  void update_ghosts(void* base, std::size_t stride, std::size_t bytes) override {
    CommTimer t(comm_time_);
    auto* b = static_cast<unsigned char*>(base);
    std::vector<MPI_Request> req(2 * peers_.size());
    for (std::size_t p = 0; p < peers_.size(); ++p) {
      rbuf_[p].resize(recv_[p].size() * bytes);
      MPI_Irecv(rbuf_[p].data(), static_cast<int>(rbuf_[p].size()), MPI_BYTE, peers_[p], 7, MPI_COMM_WORLD,
                &req[p]);
    }
    for (std::size_t p = 0; p < peers_.size(); ++p) {
      sbuf_[p].resize(send_[p].size() * bytes);
      for (std::size_t k = 0; k < send_[p].size(); ++k)
        std::memcpy(sbuf_[p].data() + k * bytes, b + send_[p][k] * stride, bytes);
      MPI_Isend(sbuf_[p].data(), static_cast<int>(sbuf_[p].size()), MPI_BYTE, peers_[p], 7, MPI_COMM_WORLD,
                &req[peers_.size() + p]);
      messages_ += 1;
      bytes_ += sbuf_[p].size();
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    for (std::size_t p = 0; p < peers_.size(); ++p)
      for (std::size_t k = 0; k < recv_[p].size(); ++k)
        std::memcpy(b + recv_[p][k] * stride, rbuf_[p].data() + k * bytes, bytes);
  }

  // The owned rows of a per-point array (C values each) on rank 0 in global order.
  std::vector<double> gather_owned(std::span<const double> local, int C) override {
    CommTimer t(comm_time_);
    const auto c = static_cast<std::size_t>(C);
    std::vector<double> mine(owned_local_.size() * c);
    for (std::size_t k = 0; k < owned_local_.size(); ++k)
      for (std::size_t q = 0; q < c; ++q) mine[k * c + q] = local[owned_local_[k] * c + q];
    std::vector<int> counts(owned_count_), displs(owned_displ_);
    for (auto& n : counts) n *= C;
    for (auto& d : displs) d *= C;
    std::vector<double> recv(rank_ == 0 ? n_global_ * c : 0);
    MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, recv.data(), counts.data(), displs.data(),
                MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (rank_ != 0) return {};
    std::vector<double> out(n_global_ * c);
    for (std::size_t p = 0; p < n_global_; ++p)
      for (std::size_t q = 0; q < c; ++q) out[rank_major_[p] * c + q] = recv[p * c + q];
    return out;
  }

  GatheredRows gather_rows(std::span<const std::uint32_t> points, std::span<const double> rows,
                           int components) override {
    CommTimer t(comm_time_);
    // One message per rank: rows of (global index, values), the index exact in a double.
    const auto c = static_cast<std::size_t>(components);
    std::vector<double> mine(points.size() * (c + 1));
    for (std::size_t k = 0; k < points.size(); ++k) {
      mine[k * (c + 1)] = static_cast<double>(global_[points[k]]);
      for (std::size_t q = 0; q < c; ++q) mine[k * (c + 1) + 1 + q] = rows[k * c + q];
    }
    const int n = static_cast<int>(mine.size());
    const GatherLayout g = gather_layout(n, size_, rank_ == 0);
    const std::vector<int>& displs = g.displs;
    std::vector<double> all(g.total);
    MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), g.counts.data(), displs.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    GatheredRows out;
    if (rank_ != 0) return out;
    // Each rank's block is ascending (its points are): merge the blocks pairwise, O(R log P).
    const std::size_t R = all.size() / (c + 1);
    std::vector<std::size_t> perm(R), bounds;
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    for (int r = 0; r < size_; ++r) bounds.push_back(static_cast<std::size_t>(displs[static_cast<std::size_t>(r)]) / (c + 1));
    bounds.push_back(R);
    auto before = [&](std::size_t a, std::size_t b) { return all[a * (c + 1)] < all[b * (c + 1)]; };
    while (bounds.size() > 2) {  // bounds: the block starts, then R
      std::vector<std::size_t> next;
      for (std::size_t k = 0; k + 1 < bounds.size(); k += 2) {
        next.push_back(bounds[k]);
        if (k + 2 < bounds.size())
          std::inplace_merge(perm.begin() + static_cast<std::ptrdiff_t>(bounds[k]),
                             perm.begin() + static_cast<std::ptrdiff_t>(bounds[k + 1]),
                             perm.begin() + static_cast<std::ptrdiff_t>(bounds[k + 2]), before);
      }
      next.push_back(R);
      bounds.swap(next);
    }
    out.global.resize(R);
    out.values.resize(R * c);
    for (std::size_t k = 0; k < R; ++k) {
      out.global[k] = static_cast<std::uint32_t>(all[perm[k] * (c + 1)]);
      for (std::size_t q = 0; q < c; ++q) out.values[k * c + q] = all[perm[k] * (c + 1) + 1 + q];
    }
    return out;
  }

  bool keeps_ghost_rows() const override { return ghost_rows_; }
  double ghost_depth() const override { return depth_; }
  std::size_t peers() const override { return peers_.size(); }
  int peer_rank(std::size_t p) const override { return peers_[p]; }
  std::span<const std::uint32_t> shared_with(std::size_t p) const override { return send_[p]; }
  std::span<const int> owner_peer() const override { return owner_peer_; }

  std::vector<std::vector<double>> exchange(const std::vector<std::vector<double>>& out) override {
    CommTimer t(comm_time_);
    const std::size_t P = peers_.size();
    if (out.size() != P) throw std::logic_error("Subdomain::exchange: one message per neighbour needed");
    // Lengths first, then the messages.
    std::vector<std::uint64_t> len_out(P), len_in(P);
    std::vector<MPI_Request> req(2 * P);
    for (std::size_t p = 0; p < P; ++p) {
      len_out[p] = out[p].size();
      MPI_Irecv(&len_in[p], 1, MPI_UINT64_T, peers_[p], 8, MPI_COMM_WORLD, &req[p]);
      MPI_Isend(&len_out[p], 1, MPI_UINT64_T, peers_[p], 8, MPI_COMM_WORLD, &req[P + p]);
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    std::vector<std::vector<double>> in(P);
    for (std::size_t p = 0; p < P; ++p) {
      in[p].resize(len_in[p]);
      MPI_Irecv(in[p].data(), static_cast<int>(len_in[p]), MPI_DOUBLE, peers_[p], 9, MPI_COMM_WORLD, &req[p]);
      MPI_Isend(out[p].data(), static_cast<int>(len_out[p]), MPI_DOUBLE, peers_[p], 9, MPI_COMM_WORLD, &req[P + p]);
      messages_ += 2;
      bytes_ += sizeof(std::uint64_t) + out[p].size() * sizeof(double);
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    return in;
  }

  std::vector<double> all_gather(std::span<const double> mine) override {
    CommTimer t(comm_time_);
    const int n = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_), 0);
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (std::size_t r = 1; r < counts.size(); ++r) displs[r] = displs[r - 1] + counts[r - 1];
    std::vector<double> all(static_cast<std::size_t>(displs.back() + counts.back()));
    MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, MPI_COMM_WORLD);
    return all;
  }

  bool any(bool v) override {
    CommTimer t(comm_time_);
    int mine = v ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    return all != 0;
  }

  void broadcast(std::span<double> values) override {
    CommTimer t(comm_time_);
    MPI_Bcast(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }
  double min(double v) override {
    CommTimer t(comm_time_);
    double r = v;
    MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    return r;
  }
  double max(double v) override {
    CommTimer t(comm_time_);
    double r = v;
    MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return r;
  }
  std::uint64_t sum(std::uint64_t v) override {
    CommTimer t(comm_time_);
    std::uint64_t r = v;
    MPI_Allreduce(&v, &r, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    return r;
  }
};

class MpiRun final : public DistributedRun {
 public:
  MpiRun(const Model& model, const SolverOptions& solver, const ContactOptions* contact)
      : model_(model), solver_(solver) {
    sub_ = std::make_shared<MpiSubdomain>();
    MpiSubdomain& s = *sub_;
    MPI_Comm_rank(MPI_COMM_WORLD, &s.rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &s.size_);
    const std::size_t N = model.points.size();
    s.n_global_ = N;
    // The serial run's internal order (Simulation: Morton unless reorder_points is off).
    if (solver.reorder_points) {
      order_ = morton_order(model.points.x);
    } else {
      order_.resize(N);
      std::iota(order_.begin(), order_.end(), 0u);
    }
    std::vector<double> xg(3 * N);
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
    s.depth_ = radius;
    s.ghost_rows_ = contact != nullptr;
    const Grid grid(xg, radius);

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

  bool root() const override { return sub_->rank_ == 0; }
  int ranks() const override { return sub_->size_; }
  const Model& local_model() const override { return local_; }
  std::shared_ptr<Subdomain> subdomain() const override { return sub_; }

  BondFilter local_filter(const BondFilter& global) const override {
    return [this, global](std::size_t i, std::size_t j) {
      // Ghost–ghost pairs are asked only when the ghosts keep rows (for the contact).
      if (!sub_->ghost_rows_ && !sub_->owned_[i] && !sub_->owned_[j]) return false;
      if (!global) return true;
      const std::size_t a = model_index_[i], b = model_index_[j];
      return global(std::min(a, b), std::max(a, b));
    };
  }

  std::uint64_t global_bonds(const Simulation& sim) override { return sub_->sum(sim.bonds().size()); }

  std::vector<double> to_model_order(std::span<const double> local, int C) override {
    const std::vector<double> g = sub_->gather_owned(local, C);
    if (!root()) return {};
    const auto c = static_cast<std::size_t>(C);
    std::vector<double> out(g.size());
    for (std::size_t p = 0; p < order_.size(); ++p)
      for (std::size_t q = 0; q < c; ++q) out[order_[p] * c + q] = g[p * c + q];
    return out;
  }

  SolverSnapshot global_snapshot(const Simulation& sim) override {
    const SolverSnapshot loc = sim.snapshot();
    const std::uint64_t hash = global_hash(sim);
    SolverSnapshot s;
    s.state.step = loc.state.step;
    s.state.time = loc.state.time;
    s.state.u = sub_->gather_owned(loc.state.u, 3);
    s.state.v = sub_->gather_owned(loc.state.v, 3);
    s.state.a = sub_->gather_owned(loc.state.a, 3);
    const std::size_t n = sim.points().size();
    for (const auto& h : loc.force_history) {
      if (h.size() % n != 0)
        throw geom::InputError("pdsolve under MPI: an external force's history is not per point");
      s.force_history.push_back(sub_->gather_owned(h, static_cast<int>(h.size() / n)));
    }
    // Bond flags: the owned rows (ghost rows are empty), placed by global row.
    const std::vector<std::uint64_t>& off = global_offsets(sim);
    {
      CommTimer t(sub_->comm_time_);
      const int mine = static_cast<int>(loc.intact.size());
      const GatherLayout g = gather_layout(mine, sub_->size_, root());
      std::vector<std::uint8_t> recv(g.total);
      MPI_Gatherv(loc.intact.data(), mine, MPI_UINT8_T, recv.data(), g.counts.data(), g.displs.data(), MPI_UINT8_T,
                  0, MPI_COMM_WORLD);
      if (root()) {
        s.intact.resize(off.back());
        std::size_t p = 0;
        for (std::uint32_t g : sub_->rank_major_) {
          std::copy_n(recv.begin() + static_cast<std::ptrdiff_t>(p), off[g + 1] - off[g],
                      s.intact.begin() + static_cast<std::ptrdiff_t>(off[g]));
          p += off[g + 1] - off[g];
        }
      }
    }
    if (!loc.inertia.empty()) {
      s.inertia = sub_->gather_owned(loc.inertia, 1);
      s.added_mass = loc.added_mass;
    }
    s.time_step = loc.time_step;
    s.time_base = loc.time_base;
    s.step_base = loc.step_base;
    s.topology_hash = hash;
    if (!root()) return {};
    return s;
  }

  SolverSnapshot local_snapshot(const SolverSnapshot& global, const Simulation& sim) override {
    const std::size_t N = order_.size();
    if (global.topology_hash != global_hash(sim) || global.intact.size() != global_offsets(sim).back())
      throw geom::InputError("restart: the checkpoint's bonds do not match this model and options "
                             "(restart with the same sample file and solver options)");
    if (global.state.u.size() != 3 * N || global.state.v.size() != 3 * N || global.state.a.size() != 3 * N)
      throw geom::InputError("restart: the checkpoint holds " + std::to_string(global.state.u.size() / 3) +
                             " points, the model " + std::to_string(N));
    const std::vector<std::uint64_t>& off = global_offsets(sim);
    const SolverSnapshot own = sim.snapshot();
    SolverSnapshot s;
    s.state.step = global.state.step;
    s.state.time = global.state.time;
    s.time_step = global.time_step;
    s.time_base = global.time_base;
    s.step_base = global.step_base;
    s.topology_hash = own.topology_hash;
    auto rows = [&](const std::vector<double>& from, std::size_t c) {
      std::vector<double> out(sub_->global_.size() * c);
      for (std::size_t k = 0; k < sub_->global_.size(); ++k)
        for (std::size_t q = 0; q < c; ++q) out[k * c + q] = from[sub_->global_[k] * c + q];
      return out;
    };
    s.state.u = rows(global.state.u, 3);
    s.state.v = rows(global.state.v, 3);
    s.state.a = rows(global.state.a, 3);
    if (!global.inertia.empty()) {
      if (global.inertia.size() != N)
        throw geom::InputError("restart: the checkpoint's mass-scaled inertia is not per point");
      s.inertia = rows(global.inertia, 1);
      s.added_mass = global.added_mass;
    }
    for (const auto& h : global.force_history) {
      if (h.size() % N != 0)
        throw geom::InputError("restart: an external force's history in the checkpoint is not per point");
      s.force_history.push_back(rows(h, h.size() / N));
    }
    for (std::size_t k = 0; k < sub_->global_.size(); ++k) {
      if (!sub_->owned_[k]) continue;
      const std::uint32_t g = sub_->global_[k];
      s.intact.insert(s.intact.end(), global.intact.begin() + static_cast<std::ptrdiff_t>(off[g]),
                      global.intact.begin() + static_cast<std::ptrdiff_t>(off[g + 1]));
    }
    return s;
  }

  bool decide(bool value) override {
    CommTimer t(sub_->comm_time_);
    int v = value ? 1 : 0;
    MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return v != 0;
  }
  double max(double value) override { return sub_->max(value); }
  double communication_time() const override { return sub_->comm_time_; }

  RankBalance balance(const Simulation& sim, double loop_time, std::uint64_t steps) override {
    const Bonds& b = sim.bonds();
    double mine[6] = {0, loop_time, sub_->comm_time_ - comm_at_loop_start_, 0,
                      static_cast<double>(sub_->messages_ - messages_at_loop_start_),
                      static_cast<double>(sub_->bytes_ - bytes_at_loop_start_)};
    for (std::size_t i = 0; i < b.points(); ++i) {
      if (sub_->owned_[i])
        mine[0] += 1.0 + static_cast<double>(b.offset[i + 1] - b.offset[i]);
      else
        mine[3] += 1;
    }
    const auto R = static_cast<std::size_t>(sub_->size_);
    std::vector<double> all(6 * R);
    MPI_Allgather(mine, 6, MPI_DOUBLE, all.data(), 6, MPI_DOUBLE, MPI_COMM_WORLD);
    RankBalance out;
    out.ranks = sub_->size_;
    double work_max = 0, work_sum = 0, busy_max = 0, busy_sum = 0, share_sum = 0, messages = 0, bytes = 0;
    for (std::size_t r = 0; r < R; ++r) {
      const double* a = &all[6 * r];
      work_max = std::max(work_max, a[0]);
      work_sum += a[0];
      const double busy = a[1] - a[2];
      busy_max = std::max(busy_max, busy);
      busy_sum += busy;
      const double share = a[1] > 0 ? a[2] / a[1] : 0.0;
      share_sum += share;
      out.communication_share_max = std::max(out.communication_share_max, share);
      out.ghost_points += a[3];
      messages += a[4];
      bytes += a[5];
    }
    out.work_imbalance = work_sum > 0 ? work_max * static_cast<double>(R) / work_sum : 1.0;
    out.time_imbalance = busy_sum > 0 ? busy_max * static_cast<double>(R) / busy_sum : 1.0;
    out.communication_share = share_sum / static_cast<double>(R);
    if (steps > 0) {
      out.messages_per_step = messages / static_cast<double>(steps);
      out.ghost_bytes_per_step = bytes / static_cast<double>(steps);
    }
    return out;
  }

  void mark_loop_start() override {
    comm_at_loop_start_ = sub_->comm_time_;
    messages_at_loop_start_ = sub_->messages_;
    bytes_at_loop_start_ = sub_->bytes_;
  }

 private:
  std::uint32_t local_index(std::uint32_t g) const {
    auto it = std::lower_bound(sub_->global_.begin(), sub_->global_.end(), g);
    return static_cast<std::uint32_t>(it - sub_->global_.begin());
  }

  // #N+1 row starts of the whole model's bonds in global internal order (collective, once).
  const std::vector<std::uint64_t>& global_offsets(const Simulation& sim) {
    if (!global_offset_.empty()) return global_offset_;
    const Bonds& b = sim.bonds();
    std::vector<std::uint64_t> len;
    for (std::uint32_t k : sub_->owned_local_) len.push_back(b.offset[k + 1] - b.offset[k]);
    std::vector<std::uint64_t> all(order_.size());
    {
      CommTimer t(sub_->comm_time_);
      MPI_Allgatherv(len.data(), static_cast<int>(len.size()), MPI_UINT64_T, all.data(), sub_->owned_count_.data(),
                     sub_->owned_displ_.data(), MPI_UINT64_T, MPI_COMM_WORLD);
    }
    global_offset_.assign(order_.size() + 1, 0);
    std::vector<std::uint64_t> by_global(order_.size());
    for (std::size_t p = 0; p < order_.size(); ++p) by_global[sub_->rank_major_[p]] = all[p];
    for (std::size_t g = 0; g < order_.size(); ++g) global_offset_[g + 1] = global_offset_[g] + by_global[g];
    return global_offset_;
  }

  // The serial run's topology hash: the reference bonds of the owned rows (each row sorted
  // back to ascending neighbours) gathered on rank 0 in global order, typed and hashed as the
  // Simulation does (collective, once).
  std::uint64_t global_hash(const Simulation& sim) {
    if (hash_known_) return hash_;
    const std::vector<std::uint64_t>& off = global_offsets(sim);
    const Bonds& b = sim.bonds();
    std::vector<std::uint32_t> nb;
    std::vector<float> xl, wt;
    for (std::uint32_t k : sub_->owned_local_) {
      std::vector<std::uint64_t> row(b.offset[k + 1] - b.offset[k]);
      std::iota(row.begin(), row.end(), b.offset[k]);
      std::sort(row.begin(), row.end(), [&](std::uint64_t p, std::uint64_t q) { return b.neighbor[p] < b.neighbor[q]; });
      for (std::uint64_t p : row) {
        nb.push_back(sub_->global_[b.neighbor[p]]);
        xl.push_back(b.xi_len[p]);
        wt.push_back(b.weight[p]);
      }
    }
    Bonds all;
    {
      CommTimer t(sub_->comm_time_);
      const int mine = static_cast<int>(nb.size());
      const GatherLayout g = gather_layout(mine, sub_->size_, root());
      const int* counts = g.counts.data();
      const int* displs = g.displs.data();
      std::vector<std::uint32_t> rnb(g.total);
      std::vector<float> rxl(g.total), rwt(g.total);
      MPI_Gatherv(nb.data(), mine, MPI_UINT32_T, rnb.data(), counts, displs, MPI_UINT32_T, 0, MPI_COMM_WORLD);
      MPI_Gatherv(xl.data(), mine, MPI_FLOAT, rxl.data(), counts, displs, MPI_FLOAT, 0, MPI_COMM_WORLD);
      MPI_Gatherv(wt.data(), mine, MPI_FLOAT, rwt.data(), counts, displs, MPI_FLOAT, 0, MPI_COMM_WORLD);
      if (root()) {
        all.offset = off;
        all.intact_count.resize(order_.size());
        all.neighbor.resize(off.back());
        all.xi_len.resize(off.back());
        all.weight.resize(off.back());
        all.type.assign(off.back(), 1);
        std::size_t p = 0;
        for (std::uint32_t g : sub_->rank_major_) {
          const std::uint64_t len = off[g + 1] - off[g];
          for (std::uint64_t e = 0; e < len; ++e, ++p) {
            all.neighbor[off[g] + e] = rnb[p];
            all.xi_len[off[g] + e] = rxl[p];
            all.weight[off[g] + e] = rwt[p];
          }
          all.intact_count[g] = static_cast<std::uint32_t>(len);
        }
      }
    }
    std::uint64_t h = 0;
    if (root()) {
      const std::size_t N = order_.size();
      std::vector<int> body(N), material(N);
      for (std::size_t g = 0; g < N; ++g) {
        body[g] = model_.points.body[order_[g]];
        material[g] = model_.bodies.material[static_cast<std::size_t>(body[g])];
      }
      std::vector<BodyKind> kind(model_.bodies.size());
      for (std::size_t k = 0; k < kind.size(); ++k) kind[k] = static_cast<BodyKind>(model_.bodies.kind[k]);
      const std::vector<double> cs =
          assign_bond_types(all, body, material, kind, model_.materials, solver_);
      h = topology_hash(order_, all, solver_, cs);
    }
    {
      CommTimer t(sub_->comm_time_);
      MPI_Bcast(&h, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    }
    hash_ = h;
    hash_known_ = true;
    return hash_;
  }

  const Model& model_;
  SolverOptions solver_;
  std::shared_ptr<MpiSubdomain> sub_;
  std::vector<std::uint32_t> order_;   // #N model index of global internal point g
  std::vector<int> owner_;             // #N rank owning global point g
  std::vector<std::uint32_t> model_index_;  // #local model index of each local point
  Model local_;
  std::vector<std::uint64_t> global_offset_;
  std::uint64_t hash_ = 0;
  bool hash_known_ = false;
  double comm_at_loop_start_ = 0;
  std::uint64_t messages_at_loop_start_ = 0, bytes_at_loop_start_ = 0;
};

}  // namespace

std::unique_ptr<DistributedRun> DistributedRun::create(const Model& model, const SolverOptions& solver,
                                                       const ContactOptions* contact) {
  if (!mpi_active()) return nullptr;
  return std::make_unique<MpiRun>(model, solver, contact);
}

}  // namespace detail

#else  // no MPI in the build

bool MpiSession::available() { return false; }
MpiSession::MpiSession(int&, char**&) {
  // Launched by mpirun all the same: say how many, so that the tool can refuse to run.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) size_ = std::max(1, std::atoi(v));
}
MpiSession::~MpiSession() = default;
void MpiSession::finish(int) {}

namespace detail {
bool mpi_active() { return false; }
int mpi_world_size() { return 1; }
int mpi_world_rank() { return 0; }
std::unique_ptr<DistributedRun> DistributedRun::create(const Model&, const SolverOptions&, const ContactOptions*) {
  return nullptr;
}
}  // namespace detail

#endif

}  // namespace pd
