#include "test_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "geom/error.hpp"

namespace test {

std::string nist_dir() {
  std::filesystem::path p(PDCGM_NIST_DIR);
  if (p.empty() || !std::filesystem::exists(p / "stl")) return "";
  return p.string();
}

std::string nist_stl(const std::string& id) {
  std::string d = nist_dir();
  if (d.empty()) return "";
  return d + "/stl/MA111-7-coarse-anm-" + id + ".stl";
}

std::filesystem::path scratch_dir(const std::string& name) {
  auto p = std::filesystem::path(PDCGM_BINARY_DIR) / "tests" / "scratch" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

namespace {
std::filesystem::path reference_path(const std::string& name) {
  return std::filesystem::path(PDCGM_SOURCE_DIR) / "data" / "reference" / (name + ".csv");
}
}  // namespace

Reference::Reference(const std::string& name) : path_(reference_path(name).string()) {
  std::ifstream in(path_);
  if (!in) throw std::runtime_error(path_ + ": no such reference; regenerate it with the command in data/reference/README.md");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line == "key,value") continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos) throw std::runtime_error(path_ + ": not a `key,value` row: " + line);
    values_[line.substr(0, comma)] = std::strtod(line.c_str() + comma + 1, nullptr);
  }
}

double Reference::at(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end())
    throw std::runtime_error(path_ + " has no '" + key + "': regenerate it (data/reference/README.md)");
  return it->second;
}

bool write_reference_requested() {
  const char* e = std::getenv("PDCGM_WRITE_REFERENCE");
  return e && std::string(e) == "1";
}

void write_reference(const std::string& name, const std::string& about, const std::string& command,
                     const std::vector<std::pair<std::string, double>>& values) {
  const std::filesystem::path path = reference_path(name);
  const std::string tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << "# " << about << "\n# regenerate: " << command << "\nkey,value\n";
    char buf[64];
    for (const auto& [key, value] : values) {
      std::snprintf(buf, sizeof buf, "%.17g", value);
      out << key << ',' << buf << '\n';
    }
    if (!out) throw std::runtime_error(tmp + ": could not be written");
  }
  std::filesystem::rename(tmp, path);
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const geom::InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace test
