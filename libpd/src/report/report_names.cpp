#include "pd/report_names.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "geom/error.hpp"

namespace pd {
namespace {

namespace fs = std::filesystem;

/// "bonds-0.15-seed1": what a pipeline's samples/<scheme>/<fraction>/seed<k>/ folder says,
/// read from the sample itself (cement --seed is the packing's seed k in pipelines/Makefile).
std::string sample_name(const SampleInfo& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "-%g-seed", s.target_cement_fraction);
  return s.scheme + buf + std::to_string(s.seed);
}

/// The folders of a file's absolute, normalised path, outermost first.
std::vector<std::string> folders_of(const std::string& file) {
  std::vector<std::string> out;
  for (const fs::path& c : fs::absolute(file).lexically_normal().parent_path().relative_path())
    out.push_back(c.string());
  return out;
}

/// True when `file` sits in a pipeline's folder of the sample it holds,
/// `<scheme>/<fraction>/seed<k>/` (pipelines/Makefile's samples/, brazilian/, triaxial/).
bool in_sample_folder(const std::vector<std::string>& dirs, const SampleInfo& s) {
  return s.scheme != "none" && dirs.size() >= 3 && dirs.back() == "seed" + std::to_string(s.seed) &&
         dirs[dirs.size() - 3] == s.scheme;
}

/// The indices of the names that more than one result has, grouped by name.
std::vector<std::vector<std::size_t>> repeated(const std::vector<std::string>& names) {
  std::map<std::string, std::vector<std::size_t>> by_name;
  for (std::size_t i = 0; i < names.size(); ++i) by_name[names[i]].push_back(i);
  std::vector<std::vector<std::size_t>> out;
  for (auto& [name, members] : by_name)
    if (members.size() > 1) out.push_back(std::move(members));
  return out;
}

}  // namespace

std::vector<std::string> result_names(const std::vector<std::string>& files,
                                      const std::vector<SampleInfo>& samples) {
  if (files.size() != samples.size())
    throw geom::InputError("result_names: " + std::to_string(files.size()) + " files but " +
                           std::to_string(samples.size()) + " sample descriptions");
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(fs::path(f).stem().string());
  const std::vector<std::string> stems = names;
  // 0. One of a sample's runs, a file other than result.h5 in the sample's own pipeline folder
  //    (`make triaxial`'s triaxial/<scheme>/<fraction>/seed<k>/p1e6.h5), is always
  //    "<sample>-<stem>", whether or not its stem repeats: a run at a pressure no other
  //    result was run at was named "p1e6" beside "clogs-0.265-seed2-p2e6" (2026-12-24).
  //    Beside such runs every uncemented body's run takes its folder ("pure-cement-p4e6").
  std::vector<bool> sample_run(files.size(), false);
  for (std::size_t i = 0; i < files.size(); ++i)
    if (stems[i] != "result" && in_sample_folder(folders_of(files[i]), samples[i])) {
      names[i] = sample_name(samples[i]) + "-" + stems[i];
      sample_run[i] = true;
    }
  const bool any_sample_run = std::find(sample_run.begin(), sample_run.end(), true) != sample_run.end();
  // 1. The sample's own description where file names repeat.
  //    An uncemented body beside them gets its folder before its stem ("pure-cement-p1e6").
  std::vector<bool> repeats(files.size(), false), beside_cemented(files.size(), false);
  for (const auto& group : repeated(stems)) {
    bool cemented = false;
    for (std::size_t i : group) cemented = cemented || samples[i].scheme != "none";
    for (std::size_t i : group) repeats[i] = true, beside_cemented[i] = cemented;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (sample_run[i]) continue;
    const std::vector<std::string> dirs = folders_of(files[i]);
    if (samples[i].scheme != "none" && repeats[i])
      names[i] = sample_name(samples[i]);
    else if (samples[i].scheme == "none" && (beside_cemented[i] || any_sample_run) && !dirs.empty())
      names[i] = dirs.back() + "-" + names[i];
  }
  //    Where that repeats too, for files of different names (one sample's runs, such as
  //    `make triaxial`'s p0.h5, p1e6.h5, …), the file's name after it.
  for (const auto& group : repeated(names)) {
    std::set<std::string> distinct;
    for (std::size_t i : group) distinct.insert(stems[i]);
    if (distinct.size() == group.size())
      for (std::size_t i : group) names[i] += "-" + stems[i];
  }
  // 2. The first folder in which the paths of a still repeated name differ.
  for (const auto& group : repeated(names)) {
    std::vector<std::vector<std::string>> dirs;
    for (std::size_t i : group) dirs.push_back(folders_of(files[i]));
    // dirs[0] is checked first, so dirs[0][c] exists when the others are compared with it.
    auto shared = [&](std::size_t c) {
      for (const auto& d : dirs)
        if (c >= d.size() || d[c] != dirs[0][c]) return false;
      return true;
    };
    std::size_t common = 0;
    while (shared(common)) ++common;
    for (std::size_t k = 0; k < group.size(); ++k)
      if (dirs[k].size() > common) names[group[k]] = dirs[k][common] + "-" + names[group[k]];
  }
  // 3. A numbered suffix for what still repeats (e.g. the same file twice): never a name
  //    that another result has.
  const std::set<std::string> all(names.begin(), names.end());
  std::set<std::string> used;
  for (auto& name : names) {
    if (used.insert(name).second) continue;
    std::string candidate;
    for (int k = 2; candidate.empty() || all.count(candidate) || used.count(candidate); ++k)
      candidate = name + "-" + std::to_string(k);
    name = candidate;
    used.insert(name);
  }
  return names;
}

}  // namespace pd
