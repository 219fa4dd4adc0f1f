#pragma once
/// @file cli.hpp
/// What every pdcgm tool shares (DESIGN.md §6): --config, --threads, --quiet, the exit-status
/// contract (0 ok, 1 bad input, 2 bad usage) and the `creator` string written to each file.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace cli {

/// Options every tool has.
struct Common {
  int threads = 0;       ///< OpenMP threads; 0 = OpenMP's default
  bool quiet = false;    ///< no progress output
  std::string creator;   ///< "<tool> <version>: <full command line>", set by run()
};

/// Adds --config (TOML, the command line wins), --quiet and, if `threads`, --threads.
void add_common(CLI::App& app, Common& common, bool threads = true);

/// Parses argv into `app`, then calls `body`. Maps CLI11 usage errors to exit status 2 and
/// every exception to status 1, printing "<tool>: error: <message>" on stderr.
/// @return the process exit status
int run(CLI::App& app, Common& common, int argc, char** argv, const std::function<void()>& body);

/// A progress line with ETA on stderr ("tool: what 12/70 (17 %), 3.2 s, ETA 15 s"), redrawn
/// at most twice a second; silent when quiet.
class Progress {
 public:
  /// @param eta_bound  the run may end before `total` (pdsolve's post-peak stop): the ETA is
  ///                   printed as an upper bound ("ETA ≤ …")
  Progress(std::string tool, std::string what, double total, bool quiet, bool eta_bound = false);
  /// Reports `done` of `total` units (and an optional extra text, e.g. the stress).
  void update(double done, const std::string& extra = "");
  /// Ends the line with the elapsed time.
  void finish(const std::string& extra = "");
  double elapsed() const;

 private:
  std::string tool_, what_;
  double total_;
  bool quiet_, eta_bound_;
  double start_, last_ = -1;
  // `done` at the first report: a restarted run's rate counts from where it restarted.
  double first_done_ = -1;
};

/// Current local time as ISO 8601, e.g. 2026-12-12T15:46:39+0000.
std::string now_iso();

}  // namespace cli
