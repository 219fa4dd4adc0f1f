// A rank's subdomain under MPI (mpi_detail.hpp, docs/mpi.md): the ghost exchange, the gathers
// to rank 0 in global order and the reductions, each timed as communication.
#ifdef PDCGM_HAVE_MPI

#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "mpi_detail.hpp"

namespace pd::detail {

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

void MpiSubdomain::update_ghosts(void* base, std::size_t stride, std::size_t bytes) {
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

std::vector<double> MpiSubdomain::gather_owned(std::span<const double> local, int C) {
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

GatheredRows MpiSubdomain::gather_rows(std::span<const std::uint32_t> points, std::span<const double> rows,
                         int components) {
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

std::vector<std::vector<double>> MpiSubdomain::exchange(const std::vector<std::vector<double>>& out) {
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

std::vector<double> MpiSubdomain::all_gather(std::span<const double> mine) {
  CommTimer t(comm_time_);
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_), 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (std::size_t r = 1; r < counts.size(); ++r) displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<double> all(static_cast<std::size_t>(displs.back() + counts.back()));
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  return all;
}

bool MpiSubdomain::any(bool v) {
  CommTimer t(comm_time_);
  int mine = v ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return all != 0;
}

void MpiSubdomain::broadcast(std::span<double> values) {
  CommTimer t(comm_time_);
  MPI_Bcast(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
}

double MpiSubdomain::min(double v) {
  CommTimer t(comm_time_);
  double r = v;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  return r;
}

double MpiSubdomain::max(double v) {
  CommTimer t(comm_time_);
  double r = v;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return r;
}

std::uint64_t MpiSubdomain::sum(std::uint64_t v) {
  CommTimer t(comm_time_);
  std::uint64_t r = v;
  MPI_Allreduce(&v, &r, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  return r;
}

}  // namespace pd::detail

#endif
