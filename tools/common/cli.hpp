#pragma once
/// @file cli.hpp
/// What every pdcgm tool shares (DESIGN.md §6): --config, --threads, --quiet, the exit-status
/// contract and the `creator` string written to each file.
///
/// Exit status, the same in every tool:
///   0  success;
///   1  bad input: the command line reads, but what it names is wrong — an input file that is
///      missing, unreadable or malformed, a value out of range (a length of 14 m where 14 mm
///      were meant), an option that has no effect with the others given;
///   2  bad usage: the command line (or its --config file) cannot be read — an unknown option
///      or config key, a config line that is not KEY = VALUE, a missing required option, a
///      value that is not a number or not one of the choices, options that exclude each other.
/// Either way stderr says "<tool>: error: <message>" naming the option, file or value.
#include <CLI/CLI.hpp>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "geom/wall_timer.hpp"

namespace cli {

/// The largest value a length option takes [m]. pdcgm models laboratory samples (centimetres)
/// of particles (millimetres); a length of 1 m or more is a millimetre value typed where the
/// option wants metres.
inline constexpr double max_length = 1.0;

/// Options every tool has.
struct Common {
  int threads = 0;       ///< OpenMP threads; 0 = OpenMP's default
  bool quiet = false;    ///< no progress output
  std::string creator;   ///< "<tool> <version>: <full command line>", set by run()

  /// A length option run() checks after parsing (check_length).
  struct Length {
    const CLI::Option* option;
    const double* value;
    bool zero_means_auto;
  };
  std::vector<Length> lengths;                    ///< filled by length()
  std::vector<const CLI::Option*> input_files;    ///< filled by input_file()
  /// Run by run() after parsing, before the checks: set the options whose command-line text
  /// is not their member (filled by add_options, option_cli.hpp).
  std::vector<std::function<void()>> after_parse;
};

/// Adds --config (TOML, the command line wins; unknown keys are errors), --quiet and, if
/// `threads`, --threads.
void add_common(CLI::App& app, Common& common, bool threads = true);

/// Marks `option` (a length in metres bound to `value`) for run()'s check_length, and returns it.
/// `zero_means_auto`: 0 is allowed (the option's "automatic" value).
/// Only a given option is checked: the defaults are plausible.
inline CLI::Option* length(Common& common, CLI::Option* option, const double& value, bool zero_means_auto = false) {
  common.lengths.push_back({option, &value, zero_means_auto});
  return option;
}

/// Marks `option` as naming input files that must exist: run() refuses a missing one with exit
/// status 1 (bad input) before the tool starts, instead of CLI11's usage error (2).
CLI::Option* input_file(Common& common, CLI::Option* option);

/// Throws geom::InputError unless `value` is a finite length in (0, max_length) metres (or 0
/// when `zero_means_auto`); the message spells the unit out and suggests the metre value of a
/// millimetre slip: "--spacing 2: lengths are in metres, so this is 2 m, …; did you mean 0.002?".
void check_length(const std::string& option, double value, bool zero_means_auto = false);

/// "A:B" of two positive numbers; every failure throws geom::InputError naming the option, the
/// value and the expected `form`. `ordered`: A ≤ B (a MIN:MAX range). `lengths`: both are lengths
/// in metres under max_length ("--size 14:20 is in metres: 14–20 m rocks; did you mean
/// 0.014:0.02?"), `what` naming the thing measured ("rocks").
std::array<double, 2> parse_pair(const std::string& text, const std::string& option, const std::string& form,
                                 bool ordered, bool lengths = false, const std::string& what = "");

/// Parses argv into `app`, then calls `body`, under the exit-status contract above: CLI11 usage
/// errors → 2; a missing input_file(), a failed check_length() and every exception of `body`
/// → 1; each printed as "<tool>: error: <message>" on stderr.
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
  geom::WallTimer timer_;  // since construction
  double last_ = -1;        // timer_ at the last line printed
  // `done` at the first report: a restarted run's rate counts from where it restarted.
  double first_done_ = -1;
};

/// Lets freed blocks of up to 4 MiB go back to the heap and keeps up to 64 MiB of free heap,
/// instead of glibc's default of unmapping blocks over 128 KiB and trimming the heap at 128 KiB.
/// A result frame's buffers (HDF5's chunk copies, the fields in input order: 0.2–0.5 MiB each
/// on a 20k-point sample) are then reused from frame to frame instead of mapped afresh, and a
/// fresh page costs a page fault: on the 20,304-point cylinder of docs/profile.md, 1000 steps,
/// the output went from 1.60 to 0.29 s of a 13.4 s loop. Results do not depend on it.
void keep_freed_memory();

/// Current local time as ISO 8601, e.g. 2026-12-12T15:46:39+0000.
std::string now_iso();

}  // namespace cli
