#pragma once
/// @file atomic_output.hpp
/// "Nothing is lost": every output is written to a temporary file next to its final path and
/// renamed over it only when complete. A crash or an exception leaves the old file (or none).
#include <string>

namespace pd {

class AtomicOutput {
 public:
  /// @param[in] path final output path; its folder must exist
  /// @throws geom::InputError if the folder does not exist
  explicit AtomicOutput(std::string path);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicOutput();

  /// Where to write now: "<path>.tmp".
  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  /// Renames the temporary file over the final path.
  void commit();

 private:
  std::string path_;
  std::string temp_;
  bool committed_ = false;
};

/// Writes `content` to `path` + ".tmp" and renames it onto `path` (DESIGN §6: output is
/// written to a temporary file and renamed), so readers never see a half-written file.
/// @throws geom::InputError naming the file and the system's reason
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace pd
