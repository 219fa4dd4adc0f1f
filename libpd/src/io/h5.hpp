#pragma once
/// @file h5.hpp
/// Private RAII wrapper over the HDF5 C API, used only inside libpd's sources. Every failure
/// throws geom::InputError naming the file and the object, never an HDF5 error stack.
///
/// Corruption is detected: every non-empty dataset is chunked with HDF5's Fletcher32 checksum,
/// and files are written in HDF5 1.10's format, which checksums the metadata (object headers
/// with their attributes, links, chunk indexes). A read that finds a mismatch throws
/// "<file>: dataset <path> failed its checksum: the file is corrupted; regenerate it with
/// <tool>" (or "the HDF5 metadata of <path>"), the tool read from the file's `creator`.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pd::h5 {

/// Owns one HDF5 identifier and closes it with the right H5*close.
class Id {
 public:
  Id() = default;
  explicit Id(hid_t id) : id_(id) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id(Id&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Id& operator=(Id&& o) noexcept;
  ~Id();
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Gives up ownership without closing.
  hid_t release() {
    hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_ = -1;
};

/// An open file plus its name for messages.
class File {
 public:
  /// Creates (truncates) `path` for writing.
  static File create(const std::string& path);
  /// Opens an existing file read-only (or read-write); says clearly when it is not HDF5.
  static File open(const std::string& path, bool writable = false);

  hid_t id() const { return id_.get(); }
  const std::string& path() const { return path_; }
  void flush() const;
  void close();

 private:
  Id id_;
  std::string path_;
};

/// Location (file or group) with the file name for messages.
struct Loc {
  hid_t id;
  const std::string& file;
};

bool exists(hid_t loc, const std::string& path);
/// Creates the group (and any missing parents) if absent; returns it open.
Id group(hid_t loc, const std::string& path);
/// Opens an existing group; throws "<file>: missing group <path>" otherwise.
Id open_group(const File& f, const std::string& path);
void remove(hid_t loc, const std::string& path);
/// Names of the links directly under `path`, in creation order if tracked, else by name.
std::vector<std::string> list(const File& f, const std::string& path);
/// Copies the objects that the root's links reach (recursively, with their attributes and
/// links in creation order) and the root's attributes from the file `from` into a new file
/// `to` (File::create's format). The copy holds no space of deleted objects: HDF5 reuses the
/// space of a deleted object only while the file stays open (its default free-space tracking
/// is not persistent) and never shrinks a file around it, so only a copy of the live objects
/// sheds it (as h5repack does).
void copy_live(const std::string& from, const std::string& to);

// --- datasets: `dims` are the row-major extents; writing creates parent groups. Each is
// chunked with a Fletcher32 checksum (empty ones excepted: no data); strings are stored
// fixed-length (NUL-padded UTF-8) so that they carry it too.
void write(hid_t loc, const std::string& path, const std::vector<double>& v, std::vector<hsize_t> dims);
void write(hid_t loc, const std::string& path, const std::vector<float>& v, std::vector<hsize_t> dims);
void write(hid_t loc, const std::string& path, const std::vector<int>& v, std::vector<hsize_t> dims);
void write(hid_t loc, const std::string& path, const std::vector<std::uint8_t>& v, std::vector<hsize_t> dims);
void write(hid_t loc, const std::string& path, const std::vector<std::uint32_t>& v, std::vector<hsize_t> dims);
void write(hid_t loc, const std::string& path, const std::vector<std::uint64_t>& v, std::vector<hsize_t> dims);
void write_strings(hid_t loc, const std::string& path, const std::vector<std::string>& v);

/// Reads a dataset, checking that it exists, that its rank is dims.size() and that every
/// extent equals dims[k] (0 = any). `dims_out` receives the actual extents.
std::vector<double> read_f8(const File& f, const std::string& path, std::vector<hsize_t> dims,
                            std::vector<hsize_t>* dims_out = nullptr);
std::vector<float> read_f4(const File& f, const std::string& path, std::vector<hsize_t> dims,
                           std::vector<hsize_t>* dims_out = nullptr);
std::vector<int> read_i4(const File& f, const std::string& path, std::vector<hsize_t> dims,
                         std::vector<hsize_t>* dims_out = nullptr);
std::vector<std::uint8_t> read_u1(const File& f, const std::string& path, std::vector<hsize_t> dims,
                                  std::vector<hsize_t>* dims_out = nullptr);
std::vector<std::uint32_t> read_u4(const File& f, const std::string& path, std::vector<hsize_t> dims,
                                   std::vector<hsize_t>* dims_out = nullptr);
std::vector<std::uint64_t> read_u8(const File& f, const std::string& path, std::vector<hsize_t> dims,
                                   std::vector<hsize_t>* dims_out = nullptr);
/// Reads n strings, fixed- or variable-length (files before 2026-12-24).
std::vector<std::string> read_strings(const File& f, const std::string& path, hsize_t n);

// --- attributes on an object (file root "/" or any group/dataset path).
void attr(hid_t loc, const std::string& obj, const std::string& name, double v);
void attr(hid_t loc, const std::string& obj, const std::string& name, std::int64_t v);
void attr(hid_t loc, const std::string& obj, const std::string& name, const std::string& v);
void attr(hid_t loc, const std::string& obj, const std::string& name, const std::vector<double>& v);
bool has_attr(const File& f, const std::string& obj, const std::string& name);
double attr_f8(const File& f, const std::string& obj, const std::string& name);
std::int64_t attr_i8(const File& f, const std::string& obj, const std::string& name);
std::string attr_str(const File& f, const std::string& obj, const std::string& name);
std::vector<double> attr_f8v(const File& f, const std::string& obj, const std::string& name,
                             std::size_t n);

}  // namespace pd::h5
