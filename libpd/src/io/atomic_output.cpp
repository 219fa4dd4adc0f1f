#include "pd/atomic_output.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "geom/error.hpp"

namespace pd {

namespace fs = std::filesystem;

AtomicOutput::AtomicOutput(std::string path) : path_(std::move(path)), temp_(path_ + ".tmp") {
  fs::path dir = fs::path(path_).parent_path();
  if (!dir.empty() && !fs::is_directory(dir))
    throw geom::InputError(path_ + ": the folder " + dir.string() +
                           " does not exist — create it first");
  if (fs::is_directory(path_))
    throw geom::InputError(path_ + ": is a folder, expected a file name");
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicOutput::commit() {
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw geom::InputError(path_ + ": cannot rename the finished file into place: " + ec.message());
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw geom::InputError("cannot write " + tmp + " (" + std::strerror(errno) +
                             "); check that its folder exists and is writable");
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw geom::InputError("cannot write " + tmp + " (disk full?); free space and rerun");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw geom::InputError("cannot rename " + tmp + " to " + path + " (" + why + ")");
  }
}

}  // namespace pd
