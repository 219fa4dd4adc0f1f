#include "cli.hpp"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <iostream>

namespace cli {

void add_common(CLI::App& app, Common& common, bool threads) {
  app.set_config("--config", "", "read options from a TOML file (the command line wins)");
  app.add_flag("-q,--quiet", common.quiet, "no progress output");
  if (threads)
    app.add_option("--threads", common.threads, "OpenMP threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
  app.set_version_flag("--version", std::string(PDCGM_VERSION));
}

namespace {

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    std::string a = argv[i];
    if (a.find_first_of(" \t\"'") != std::string::npos) a = "'" + a + "'";
    s += a;
  }
  return s;
}

}  // namespace

int run(CLI::App& app, Common& common, int argc, char** argv, const std::function<void()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  common.creator = app.get_name() + " " + PDCGM_VERSION + ": " + command_line(argc, argv);
  if (common.threads > 0) omp_set_num_threads(common.threads);
  try {
    body();
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

namespace {

double wall_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

std::string duration(double s) {
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

}  // namespace

Progress::Progress(std::string tool, std::string what, double total, bool quiet, bool eta_bound)
    : tool_(std::move(tool)),
      what_(std::move(what)),
      total_(total),
      quiet_(quiet),
      eta_bound_(eta_bound),
      start_(wall_seconds()) {}

double Progress::elapsed() const { return wall_seconds() - start_; }

void Progress::update(double done, const std::string& extra) {
  if (quiet_) return;
  if (first_done_ < 0) first_done_ = done;
  const double now = wall_seconds();
  // A terminal gets one line redrawn twice a second; a log file a new line every 10 s.
  const bool tty = isatty(STDERR_FILENO);
  if (last_ >= 0 && now - last_ < (tty ? 0.5 : 10.0)) return;
  last_ = now;
  const double t = now - start_;
  const double frac = total_ > 0 ? done / total_ : 0;
  // The rate of this process: from the first report's `done` (a restart starts part way).
  const double gained = total_ > 0 ? (done - first_done_) / total_ : 0;
  // Below 1 % gained (or in the first second) the rate is still the start-up's: no ETA yet.
  std::string eta = gained >= 0.01 && t > 1.0 ? duration(t * (1 - frac) / gained) : "?";
  std::fprintf(stderr, "%s%s: %s %.0f/%.0f (%.0f %%), %s, ETA %s%s%s%s%s", tty ? "\r" : "",
               tool_.c_str(), what_.c_str(), done, total_, 100 * frac, duration(t).c_str(),
               eta_bound_ && eta != "?" ? "≤ " : "", eta.c_str(), extra.empty() ? "" : ", ", extra.c_str(),
               tty ? "\033[K" : "\n");
  std::fflush(stderr);
}

void Progress::finish(const std::string& extra) {
  if (quiet_) return;
  const bool tty = isatty(STDERR_FILENO);
  std::fprintf(stderr, "%s%s: %s done in %s%s%s%s\n", tty ? "\r" : "", tool_.c_str(),
               what_.c_str(), duration(elapsed()).c_str(), extra.empty() ? "" : ", ",
               extra.c_str(), tty ? "\033[K" : "");
}

std::string now_iso() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&t));
  return buf;
}

}  // namespace cli
