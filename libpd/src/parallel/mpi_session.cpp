// The MPI session of the tools (pd/mpi_session.hpp, docs/mpi.md): MPI_Init and MPI_Finalize
// when an MPI launcher started the process, and the world's size and rank. Compiled without
// MPI, a single-rank session that still reads the launcher's rank count.
#include <algorithm>
#include <cstdlib>

#include "distributed_run.hpp"
#include "pd/mpi_session.hpp"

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
}  // namespace detail

#endif

}  // namespace pd
