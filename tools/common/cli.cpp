#include "cli.hpp"

#include <malloc.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "geom/error.hpp"

namespace cli {

namespace {

// Whether a progress line is drawn on a terminal without its newline yet: an error printed
// then starts a line of its own instead of trailing the progress.
bool progress_line_open = false;

// Edit distance of two option names, for "did you mean" on a misspelt config key.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// CLI11's TOML reader takes any line: one without '=' becomes a flag named by the whole line
// ("this is [not toml" → an option of that name), and unknown keys are dropped. This one
// first checks every line is blank, a comment or KEY = VALUE (an array value may run over
// several lines) with KEY an option of the tool, and names the line of the first that is not.
class StrictToml : public CLI::ConfigTOML {
 public:
  explicit StrictToml(const CLI::App& app) : app_(app) {}

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    std::ostringstream text;
    text << input.rdbuf();
    std::istringstream lines(text.str());
    std::string line;
    bool in_array = false;
    for (int number = 1; std::getline(lines, line); ++number) {
      const std::string at = "line " + std::to_string(number) + ": ";
      CLI::detail::trim(line);
      if (in_array) {
        in_array = line.find(']') == std::string::npos;
        continue;
      }
      if (line.empty() || line.front() == '#') continue;
      const auto eq = line.find('=');
      if (line.front() == '[')
        throw CLI::ConfigError(at + "'" + line + "': tables ([name]) are not used; write KEY = VALUE lines only");
      if (eq == std::string::npos)
        throw CLI::ConfigError(at + "'" + line + "' is not KEY = VALUE (TOML), e.g. spacing = 0.002");
      std::string key = CLI::detail::trim_copy(line.substr(0, eq));
      CLI::detail::remove_quotes(key);
      if (key.empty()) throw CLI::ConfigError(at + "'" + line + "' has no key before '='");
      if (!known(key)) throw CLI::ConfigError(at + unknown_key(key));
      const std::string value = CLI::detail::trim_copy(line.substr(eq + 1));
      if (value.empty()) throw CLI::ConfigError(at + "key '" + key + "' has no value after '='");
      in_array = value.front() == '[' && value.find(']') == std::string::npos;
    }
    std::istringstream again(text.str());
    return CLI::ConfigTOML::from_config(again);
  }

 private:
  const CLI::App& app_;

  const CLI::Option* find(const std::string& key) const {
    if (const auto* o = app_.get_option_no_throw("--" + key)) return o;
    if (key.size() == 1)
      if (const auto* o = app_.get_option_no_throw("-" + key)) return o;
    return app_.get_option_no_throw(key);
  }
  bool known(const std::string& key) const {
    const auto* o = find(key);
    return o && o->get_configurable();
  }
  std::string unknown_key(const std::string& key) const {
    std::string best;
    std::size_t best_distance = 3;  // further than 2 edits is another word, not a slip
    for (const auto* o : app_.get_options()) {
      for (const auto& name : o->get_lnames()) {
        const std::size_t d = edit_distance(key, name);
        if (d < best_distance) best = name, best_distance = d;
      }
    }
    return "unknown key '" + key + "': " + app_.get_name() + " has no option --" + key +
           (best.empty() ? "" : "; did you mean " + best + "?") + " (" + app_.get_name() +
           " --help lists the options)";
  }
};

}  // namespace

void add_common(CLI::App& app, Common& common, bool threads) {
  app.set_config("--config", "", "read options from a TOML file of KEY = VALUE lines, KEY an option's long "
                 "name (the command line wins; an unknown key is an error)");
  app.config_formatter(std::make_shared<StrictToml>(app));
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_flag("-q,--quiet", common.quiet, "no progress output");
  if (threads)
    app.add_option("--threads", common.threads, "OpenMP threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
  app.set_version_flag("--version", std::string(PDCGM_VERSION));
}

CLI::Option* input_file(Common& common, CLI::Option* option) {
  common.input_files.push_back(option);
  return option;
}

void check_length(const std::string& option, double value, bool zero_means_auto) {
  std::ostringstream given;
  given << option << " " << value;
  if (zero_means_auto && value == 0) return;
  if (!std::isfinite(value) || !(value > 0))
    throw geom::InputError(given.str() + ": give a positive length in metres" +
                           (zero_means_auto ? " (or 0 for the automatic value)" : ""));
  if (value >= max_length) {
    std::ostringstream why;
    why << given.str() << ": lengths are in metres, so this is " << value << " m, and pdcgm's lengths are under "
        << max_length << " m (samples of centimetres, particles of millimetres); did you mean " << value * 1e-3
        << " (" << value << " mm)?";
    throw geom::InputError(why.str());
  }
}

std::array<double, 2> parse_pair(const std::string& text, const std::string& option, const std::string& form,
                                 bool ordered, bool lengths, const std::string& what) {
  const auto fail = [&](const std::string& why) {
    throw geom::InputError(option + " '" + text + "': " + why + "; give " + form);
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) fail("no ':' between the two numbers");
  std::array<double, 2> v{};
  const std::string part[2] = {text.substr(0, colon), text.substr(colon + 1)};
  for (int k = 0; k < 2; ++k) {
    std::size_t used = 0;
    try {
      v[k] = std::stod(part[k], &used);
    } catch (const std::exception&) {
      fail("'" + part[k] + "' is not a number");
    }
    if (used != part[k].size()) fail("'" + part[k] + "' is not a number");
    if (!(v[k] > 0) || !std::isfinite(v[k])) fail("both must be positive");
  }
  if (ordered && v[0] > v[1]) fail("MIN is larger than MAX");
  if (lengths && std::max(v[0], v[1]) >= max_length) {
    std::ostringstream why;
    why << option << " " << text << " is in metres: " << v[0] << (ordered ? "–" : " x ") << v[1] << " m"
        << (what.empty() ? "" : " " + what) << ", and pdcgm's lengths are under " << max_length
        << " m; did you mean " << v[0] * 1e-3 << ":" << v[1] * 1e-3 << "?";
    throw geom::InputError(why.str());
  }
  return v;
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
  } catch (const CLI::FileError& e) {
    // The --config file is missing: bad input, as any other missing file.
    const auto* config = app.get_config_ptr();
    std::cerr << app.get_name() << ": error: --config "
              << (config && config->count() ? config->as<std::string>() + ": no such file — check the path" : e.what())
              << "\n";
    return 1;
  } catch (const CLI::ConfigError& e) {
    const auto* config = app.get_config_ptr();
    const std::string file = config && config->count() ? config->as<std::string>() + ": " : "";
    std::cerr << app.get_name() << ": error: --config " << file << e.what() << "\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  common.creator = app.get_name() + " " + PDCGM_VERSION + ": " + command_line(argc, argv);
  if (common.threads > 0) omp_set_num_threads(common.threads);
  try {
    for (const auto& apply : common.after_parse) apply();
    for (const auto* o : common.input_files)
      for (const auto& path : o->results())
        if (!std::filesystem::is_regular_file(path))
          throw geom::InputError(path + (std::filesystem::exists(path) ? ": not a file" : ": no such file") +
                                 " — check the path");
    for (const auto& l : common.lengths)
      if (l.option->count()) check_length(l.option->get_name(), *l.value, l.zero_means_auto);
    body();
  } catch (const std::exception& e) {
    if (progress_line_open) std::cerr << "\n";
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

namespace {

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
      eta_bound_(eta_bound) {}

double Progress::elapsed() const { return timer_.seconds(); }

void Progress::update(double done, const std::string& extra) {
  if (quiet_) return;
  if (first_done_ < 0) first_done_ = done;
  const double t = timer_.seconds();
  // A terminal gets one line redrawn twice a second; a log file a new line every 10 s.
  const bool tty = isatty(STDERR_FILENO);
  if (last_ >= 0 && t - last_ < (tty ? 0.5 : 10.0)) return;
  last_ = t;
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
  progress_line_open = tty;
}

void Progress::finish(const std::string& extra) {
  if (quiet_) return;
  const bool tty = isatty(STDERR_FILENO);
  std::fprintf(stderr, "%s%s: %s done in %s%s%s%s\n", tty ? "\r" : "", tool_.c_str(),
               what_.c_str(), duration(elapsed()).c_str(), extra.empty() ? "" : ", ",
               extra.c_str(), tty ? "\033[K" : "");
  progress_line_open = false;
}

void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
}

std::string now_iso() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&t));
  return buf;
}

}  // namespace cli
