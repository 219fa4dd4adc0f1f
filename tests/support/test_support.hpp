#pragma once
/// @file test_support.hpp
/// Paths and small helpers shared by the test binaries.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace test {

/// NIST MA111 folder, or "" when absent (tests that need it call GTEST_SKIP).
std::string nist_dir();
/// Path of NIST particle `id` (e.g. "00002") STL, or "" when absent.
std::string nist_stl(const std::string& id);
/// A fresh empty directory under the build tree for one test's files.
std::filesystem::path scratch_dir(const std::string& name);

/// The message of the geom::InputError that `f` throws, or "" if it throws none.
std::string input_error_of(const std::function<void()>& f);
/// Whether `s` contains `part`.
bool contains(const std::string& s, const std::string& part);
/// The whole file at `path`, byte for byte ("" when it cannot be read).
std::string read_file(const std::filesystem::path& path);

/// A committed reference: the numbers of a run too slow for every CI run (a 0.01/s cylinder,
/// twelve paper-size packings), kept in data/reference/NAME.csv (`key,value` rows under `#`
/// comment lines that say what made them and the command that regenerates them). The fast
/// tests compare against it; a test with `Reference` in its name (ctest label `reference`,
/// which CI does not run) redoes the slow run and checks that it still gives these numbers.
class Reference {
 public:
  /// Reads data/reference/NAME.csv; throws std::runtime_error naming the file when it is absent.
  explicit Reference(const std::string& name);
  /// The value of `key`; throws std::runtime_error naming the file and the key when absent.
  double at(const std::string& key) const;

 private:
  std::string path_;
  std::map<std::string, double> values_;
};

/// Whether a reference test writes its fresh numbers (PDCGM_WRITE_REFERENCE=1) rather than
/// comparing them with the committed ones.
bool write_reference_requested();

/// Writes data/reference/NAME.csv (to a temporary file, then renamed): `about` and `command`
/// as comment lines, then `values` in order.
void write_reference(const std::string& name, const std::string& about, const std::string& command,
                     const std::vector<std::pair<std::string, double>>& values);

}  // namespace test
