// The MPI session of mpi_session.cpp (docs/mpi.md): a process that no MPI launcher started is one
// rank and behaves as a build without MPI. The distributed run itself is checked against the
// serial one by tests/cli/mpi.sh (it needs mpirun).
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "pd/mpi_session.hpp"

namespace {

// Unsets the launchers' variables for the test's scope and restores them after it.
class NoLauncher {
 public:
  NoLauncher() {
    for (const char* name : kNames) {
      const char* v = std::getenv(name);
      saved_.push_back(v ? std::optional<std::string>(v) : std::nullopt);
      unsetenv(name);
    }
  }
  ~NoLauncher() {
    for (std::size_t i = 0; i < saved_.size(); ++i)
      if (saved_[i]) setenv(kNames[i], saved_[i]->c_str(), 1);
  }

 private:
  static constexpr const char* kNames[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"};
  std::vector<std::optional<std::string>> saved_;
};

TEST(MpiRun, WithoutALauncherTheSessionIsOneRank) {
  const NoLauncher env;
  int argc = 1;
  char name[] = "test_pd";
  char* args[] = {name, nullptr};
  char** argv = args;
  pd::MpiSession session(argc, argv);
  EXPECT_EQ(session.rank(), 0);
  EXPECT_EQ(session.size(), 1);
  // A failure on a single rank ends only this process (no MPI_Abort): returns here.
  session.finish(1);
  EXPECT_EQ(argc, 1);
  EXPECT_EQ(argv, args);
}

}  // namespace
