// Files, groups and the checksum errors of the HDF5 wrapper (h5.hpp).
#include "h5.hpp"

#include <cstring>
#include <filesystem>

#include "geom/error.hpp"
#include "h5_detail.hpp"

namespace pd::h5 {

namespace detail {

[[noreturn]] void fail(const std::string& msg) { throw geom::InputError(msg); }

}  // namespace detail

namespace {

// The wrapper's shared helpers (h5_detail.hpp).
using namespace detail;

/// HDF5 prints its error stack to stderr by default; we report errors ourselves, one message
/// each. Debian's HDF5 is thread-safe, which keeps that setting per thread: every File sets it
/// on the thread that opens or creates the file.
void silence_error_stack() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

/// True when HDF5's current error stack holds a failed checksum: the Fletcher32 filter of a
/// dataset's chunk, or a metadata block (object header, B-tree, heap, superblock: HDF5 1.10's
/// file format checksums them all). Call straight after the failed call, before any other
/// HDF5 call replaces the stack (H5Ewalk2 itself leaves it as it is).
bool checksum_failed() {
  bool found = false;
  auto visit = [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
    // HDF5 1.10's messages for a mismatch: the Fletcher32 filter's, and the metadata
    // cache's ("incorrect metadata checksum after all read attempts"). "unable to allocate
    // Fletcher32 checksum destination buffer" is not one.
    if (e->desc && (std::strstr(e->desc, "detected by Fletcher32 checksum") ||
                    std::strstr(e->desc, "incorrect metadata checksum")))
      *static_cast<bool*>(data) = true;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, visit, &found);
  return found;
}

/// The pdcgm tool that wrote the file open as `loc`, from the first word of its root
/// `creator` attribute ("cement 0.9: cement packing.h5 ..."); empty where that is unreadable
/// (the root's own header may be the corrupted block) or names no pdcgm tool.
std::string creator_tool(hid_t loc) {
  if (H5Aexists_by_name(loc, "/", "creator", H5P_DEFAULT) <= 0) return "";
  Id a(H5Aopen_by_name(loc, "/", "creator", H5P_DEFAULT, H5P_DEFAULT));
  Id type(a.valid() ? H5Aget_type(a.get()) : -1);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0)
    return "";
  char* p = nullptr;
  if (H5Aread(a.get(), type.get(), &p) < 0 || !p) return "";
  std::string creator = p;
  H5free_memory(p);
  std::string tool = creator.substr(0, creator.find(' '));
  for (const char* t : {"mesh2points", "pack", "cement", "pdsolve", "postproc", "rockgen"})
    if (tool == t) return tool;
  return "";
}

}  // namespace

namespace detail {

void throw_if_corrupted(hid_t loc, const std::string& path, const std::string& object, bool raw) {
  if (!checksum_failed()) return;
  const std::string tool = creator_tool(loc);
  const std::string what = raw               ? "dataset " + object
                           : object.empty()  ? std::string("the superblock")
                           : object == "/"   ? std::string("the HDF5 metadata of the root group /")
                                             : "the HDF5 metadata of " + object;
  fail(path + ": " + what + " failed its checksum: the file is corrupted; regenerate it with " +
       (tool.empty() ? std::string("the pdcgm tool that wrote it (mesh2points, pack, cement or "
                                   "pdsolve)")
                     : tool));
}

std::string file_name(hid_t loc) {
  ssize_t n = H5Fget_name(loc, nullptr, 0);
  if (n <= 0) return "?";
  std::string s(static_cast<std::size_t>(n), '\0');
  H5Fget_name(loc, s.data(), s.size() + 1);
  return s;
}

Id link_create_plist() {
  Id lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

}  // namespace detail

Id& Id::operator=(Id&& o) noexcept {
  if (this != &o) {
    this->~Id();
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

Id::~Id() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: H5Oclose(id_); break;
  }
  id_ = -1;
}

File File::create(const std::string& path) {
  silence_error_stack();
  File f;
  f.path_ = path;
  Id fcpl(H5Pcreate(H5P_FILE_CREATE));
  // Creation order lets readers list frames and bodies in the order they were written.
  H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  // HDF5 1.10's file format (superblock 3, object header 2) keeps a checksum on every block of
  // metadata, so a flipped byte there is reported like one in a dataset's Fletcher32-checked
  // data; it also indexes a dataset of one chunk without a B-tree (most of ours), which keeps
  // the files the size they were unchunked. Readable by HDF5 1.10 and later (Debian 12: 1.10.8;
  // ParaView 5.11). A file opened for writing keeps its format (H5Fopen raises the low bound to
  // the superblock's version).
  Id fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110);
  f.id_ = Id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!f.id_.valid())
    fail(path + ": cannot create the file — check that the folder exists and is writable");
  return f;
}

File File::open(const std::string& path, bool writable) {
  silence_error_stack();
  namespace fs = std::filesystem;
  if (!fs::exists(path)) fail(path + ": no such file — check the path");
  if (fs::is_directory(path)) fail(path + ": is a folder, expected an HDF5 file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    fail(path + ": not an HDF5 file — pdcgm tools exchange .h5 files written by mesh2points, "
                "pack, cement or pdsolve");
  File f;
  f.path_ = path;
  f.id_ = Id(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.id_.valid()) {
    throw_if_corrupted(-1, path, "", false);
    fail(path + ": cannot open the HDF5 file (damaged or locked?)");
  }
  return f;
}

void File::flush() const { H5Fflush(id_.get(), H5F_SCOPE_GLOBAL); }

void File::close() {
  if (!id_.valid()) return;
  if (H5Fclose(id_.release()) < 0) fail(path_ + ": error while closing (disk full?)");
}

bool exists(hid_t loc, const std::string& path) {
  // H5Lexists fails on missing intermediate groups, so walk the path component by component.
  std::string cur;
  std::size_t pos = 0;
  if (path == "/") return true;
  while (pos < path.size()) {
    std::size_t next = path.find('/', pos);
    if (next == std::string::npos) next = path.size();
    std::string part = path.substr(pos, next - pos);
    pos = next + 1;
    if (part.empty()) {
      if (cur.empty()) cur = "/";
      continue;
    }
    cur += (cur.empty() || cur.back() == '/') ? part : "/" + part;
    const htri_t found = H5Lexists(loc, cur.c_str(), H5P_DEFAULT);
    if (found < 0) throw_if_corrupted(loc, file_name(loc), cur, false);
    if (found <= 0) return false;
  }
  return true;
}

Id group(hid_t loc, const std::string& path) {
  if (exists(loc, path)) return Id(H5Gopen2(loc, path.c_str(), H5P_DEFAULT));
  Id lcpl = link_create_plist();
  Id gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  Id g(H5Gcreate2(loc, path.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT));
  if (!g.valid()) fail(file_name(loc) + ": cannot create group " + path);
  return g;
}

Id open_group(const File& f, const std::string& path) {
  if (!exists(f.id(), path)) fail(f.path() + ": missing group " + path);
  Id g(H5Gopen2(f.id(), path.c_str(), H5P_DEFAULT));
  if (!g.valid()) {
    throw_if_corrupted(f.id(), f.path(), path, false);
    fail(f.path() + ": " + path + " is not a group");
  }
  return g;
}

void remove(hid_t loc, const std::string& path) {
  if (exists(loc, path)) H5Ldelete(loc, path.c_str(), H5P_DEFAULT);
}

std::vector<std::string> list(const File& f, const std::string& path) {
  Id g = open_group(f, path);
  auto damaged = [&] {
    throw_if_corrupted(f.id(), f.path(), path, false);
    fail(f.path() + ": cannot list group " + path + " (file damaged?)");
  };
  H5G_info_t info;
  if (H5Gget_info(g.get(), &info) < 0) damaged();
  Id gcpl(H5Gget_create_plist(g.get()));
  unsigned flags = 0;
  H5Pget_link_creation_order(gcpl.get(), &flags);
  H5_index_t index = (flags & H5P_CRT_ORDER_TRACKED) ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t n = H5Lget_name_by_idx(g.get(), ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) damaged();
    std::string s(static_cast<std::size_t>(n), '\0');
    if (H5Lget_name_by_idx(g.get(), ".", index, H5_ITER_INC, i, s.data(), s.size() + 1, H5P_DEFAULT) < 0)
      damaged();
    names.push_back(s);
  }
  return names;
}

}  // namespace pd::h5
