#pragma once
/// @file mpi_session.hpp
/// The MPI environment of a tool (pdsolve under mpirun, docs/mpi.md). Started only when the
/// process was launched by an MPI launcher (mpirun sets OMPI_COMM_WORLD_SIZE, PMI_SIZE or
/// PMIX_RANK), so that a tool run without mpirun behaves exactly as one built without MPI.
namespace pd {

class MpiSession {
 public:
  /// Initialises MPI (threads: funneled, OpenMP inside each rank) when launched by mpirun and
  /// the build has MPI; otherwise a single rank.
  MpiSession(int& argc, char**& argv);
  /// Finalises MPI (if this session started it).
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  /// Processes of the run (built without MPI: how many mpirun started, each on its own).
  int size() const { return size_; }
  /// Whether libpd was built with MPI.
  static bool available();
  /// Ends the session with the tool's exit status: a failure on several ranks aborts them all
  /// (MPI_Abort), so that no rank waits forever in a collective the failed one left.
  void finish(int status);

 private:
  int rank_ = 0;
  int size_ = 1;
  bool started_ = false;
};

}  // namespace pd
