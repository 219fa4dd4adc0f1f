#include "pd/atomic_output.hpp"

#include <filesystem>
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

}  // namespace pd
