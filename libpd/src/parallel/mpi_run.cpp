// The distributed run of pdsolve under MPI (docs/mpi.md): the gathers, snapshots, topology
// hash and balance that make a run on R ranks reproduce the serial run bit for bit. The
// decomposition is in mpi_decompose.cpp, a rank's exchanges in mpi_subdomain.cpp and the
// session in mpi_session.cpp. Compiled without MPI, there is no distributed run.
#include <algorithm>
#include <memory>
#include <numeric>
#include <string>

#include "distributed_run.hpp"
#include "geom/error.hpp"
#include "simulation_detail.hpp"

#ifdef PDCGM_HAVE_MPI
#include <mpi.h>

#include "mpi_detail.hpp"
#endif

namespace pd::detail {

#ifdef PDCGM_HAVE_MPI

BondFilter MpiRun::local_filter(const BondFilter& global) const {
  return [this, global](std::size_t i, std::size_t j) {
    // Ghost–ghost pairs are asked only when the ghosts keep rows (for the contact).
    if (!sub_->ghost_rows_ && !sub_->owned_[i] && !sub_->owned_[j]) return false;
    if (!global) return true;
    const std::size_t a = model_index_[i], b = model_index_[j];
    return global(std::min(a, b), std::max(a, b));
  };
}

std::vector<double> MpiRun::to_model_order(std::span<const double> local, int C) {
  const std::vector<double> g = sub_->gather_owned(local, C);
  if (!root()) return {};
  const auto c = static_cast<std::size_t>(C);
  std::vector<double> out(g.size());
  for (std::size_t p = 0; p < order_.size(); ++p)
    for (std::size_t q = 0; q < c; ++q) out[order_[p] * c + q] = g[p * c + q];
  return out;
}

SolverSnapshot MpiRun::global_snapshot(const Simulation& sim) {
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

SolverSnapshot MpiRun::local_snapshot(const SolverSnapshot& global, const Simulation& sim) {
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

bool MpiRun::decide(bool value) {
  CommTimer t(sub_->comm_time_);
  int v = value ? 1 : 0;
  MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return v != 0;
}

RankBalance MpiRun::balance(const Simulation& sim, double loop_time, std::uint64_t steps) {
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

void MpiRun::mark_loop_start() {
  comm_at_loop_start_ = sub_->comm_time_;
  messages_at_loop_start_ = sub_->messages_;
  bytes_at_loop_start_ = sub_->bytes_;
}

std::uint32_t MpiRun::local_index(std::uint32_t g) const {
  auto it = std::lower_bound(sub_->global_.begin(), sub_->global_.end(), g);
  return static_cast<std::uint32_t>(it - sub_->global_.begin());
}

const std::vector<std::uint64_t>& MpiRun::global_offsets(const Simulation& sim) {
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

std::uint64_t MpiRun::global_hash(const Simulation& sim) {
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

std::unique_ptr<DistributedRun> DistributedRun::create(const Model& model, const SolverOptions& solver,
                                                       const ContactOptions* contact) {
  if (!mpi_active()) return nullptr;
  return std::make_unique<MpiRun>(model, solver, contact);
}

#else  // no MPI in the build

std::unique_ptr<DistributedRun> DistributedRun::create(const Model&, const SolverOptions&, const ContactOptions*) {
  return nullptr;
}

#endif

}  // namespace pd::detail
