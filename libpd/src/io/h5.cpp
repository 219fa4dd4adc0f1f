// Over 500 lines: the whole HDF5 wrapper (files, datasets, attributes, strings) behind one private header.
#include "h5.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <type_traits>
#include <fstream>
#include <sstream>

#include "geom/error.hpp"

namespace pd::h5 {

namespace {

[[noreturn]] void fail(const std::string& msg) { throw geom::InputError(msg); }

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

/// After an HDF5 call on `object` in the file `path` (open as `loc`) failed: throws "the file
/// is corrupted" where a checksum failed, and returns otherwise, for the caller's own message.
/// `raw`: the call read the dataset's data (its Fletcher32 checksum), else the file's
/// metadata (object headers, links, attributes; `object` empty: the superblock).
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

std::string shape_str(const std::vector<hsize_t>& d) {
  std::ostringstream o;
  o << '[';
  for (std::size_t i = 0; i < d.size(); ++i) o << (i ? "," : "") << d[i];
  o << ']';
  return o.str();
}

template <class T>
hid_t mem_type();
template <> hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t mem_type<float>() { return H5T_NATIVE_FLOAT; }
template <> hid_t mem_type<int>() { return H5T_NATIVE_INT; }
template <> hid_t mem_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t mem_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <> hid_t mem_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }

/// File types of the schema (DESIGN.md §2): little-endian, explicit widths.
template <class T>
hid_t file_type();
template <> hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> hid_t file_type<float>() { return H5T_IEEE_F32LE; }
template <> hid_t file_type<int>() { return H5T_STD_I32LE; }
template <> hid_t file_type<std::uint8_t>() { return H5T_STD_U8LE; }
template <> hid_t file_type<std::uint32_t>() { return H5T_STD_U32LE; }
template <> hid_t file_type<std::uint64_t>() { return H5T_STD_U64LE; }

template <class T> const char* type_name();
template <> const char* type_name<double>() { return "f8 (float)"; }
template <> const char* type_name<float>() { return "f4 (float)"; }
template <> const char* type_name<int>() { return "i4 (integer)"; }
template <> const char* type_name<std::uint8_t>() { return "u1 (integer)"; }
template <> const char* type_name<std::uint32_t>() { return "u4 (integer)"; }
template <> const char* type_name<std::uint64_t>() { return "u8 (integer)"; }

Id link_create_plist() {
  Id lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

/// Elements of the largest chunk (512 KiB of f8): big enough that a frame's u is a few chunks,
/// small enough for HDF5's default 1 MiB chunk cache.
constexpr hsize_t kChunkElements = 65536;

/// Creation properties of every dataset: chunked, so that each chunk carries HDF5's Fletcher32
/// checksum and a reader detects a corrupted file instead of computing on flipped bits.
/// Datasets of fewer than kChunkElements values are one chunk; larger ones are cut into
/// chunks of whole rows and, where `compress`, shuffled and deflated (frames of u and v are
/// smooth and compress well). An empty dataset stays contiguous: it has no data to checksum,
/// and a chunk may not exceed a fixed extent of 0.
Id dataset_create_plist(const std::vector<hsize_t>& dims, bool compress) {
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE));
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  if (n == 0 || dims.empty()) return dcpl;
  std::vector<hsize_t> chunk = dims;
  if (n >= kChunkElements) {
    const hsize_t row = n / dims[0];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], kChunkElements / row));
    if (compress) {
      H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), 1);
    }
  }
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  // Last in the pipeline: the checksum covers the bytes as stored, so a flipped bit in a
  // deflated chunk is reported as such, before inflate fails on it.
  H5Pset_fletcher32(dcpl.get());
  return dcpl;
}

template <class T>
void write_impl(hid_t loc, const std::string& path, const T* data, std::vector<hsize_t> dims) {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Id lcpl = link_create_plist();
  Id dcpl = dataset_create_plist(dims, true);
  if (exists(loc, path)) H5Ldelete(loc, path.c_str(), H5P_DEFAULT);
  Id ds(H5Dcreate2(loc, path.c_str(), file_type<T>(), space.get(), lcpl.get(), dcpl.get(),
                   H5P_DEFAULT));
  if (!ds.valid()) fail(file_name(loc) + ": cannot create dataset " + path);
  if (n > 0 && H5Dwrite(ds.get(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(file_name(loc) + ": cannot write dataset " + path + " (disk full?)");
}

Id open_dataset(const File& f, const std::string& path) {
  if (!exists(f.id(), path))
    fail(f.path() + ": missing dataset " + path +
         " — the file is incomplete or from another tool; re-create it with the tool of its stage");
  Id ds(H5Dopen2(f.id(), path.c_str(), H5P_DEFAULT));
  if (!ds.valid()) {
    throw_if_corrupted(f.id(), f.path(), path, false);
    fail(f.path() + ": " + path + " is not a dataset");
  }
  return ds;
}

std::vector<hsize_t> check_shape(const File& f, const std::string& path, hid_t ds,
                                 const std::vector<hsize_t>& want) {
  Id space(H5Dget_space(ds));
  int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> got(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), got.data(), nullptr);
  bool ok = got.size() == want.size();
  for (std::size_t k = 0; ok && k < want.size(); ++k) ok = want[k] == 0 || want[k] == got[k];
  if (!ok) {
    std::vector<hsize_t> w = want;
    std::ostringstream o;
    o << '[';
    for (std::size_t k = 0; k < w.size(); ++k) {
      o << (k ? "," : "");
      if (w[k]) o << w[k]; else o << '*';
    }
    o << ']';
    fail(f.path() + ": dataset " + path + " has shape " + shape_str(got) + ", expected " + o.str());
  }
  return got;
}

template <class T>
std::vector<T> read_impl(const File& f, const std::string& path, std::vector<hsize_t> dims,
                         std::vector<hsize_t>* dims_out) {
  Id ds = open_dataset(f, path);
  Id type(H5Dget_type(ds.get()));
  H5T_class_t cls = H5Tget_class(type.get());
  bool want_float = std::is_floating_point_v<T>;
  if ((want_float && cls != H5T_FLOAT) || (!want_float && cls != H5T_INTEGER))
    fail(f.path() + ": dataset " + path + " has the wrong type, expected " + type_name<T>());
  auto got = check_shape(f, path, ds.get(), dims);
  hsize_t n = 1;
  for (hsize_t d : got) n *= d;
  std::vector<T> v(n);
  if (n > 0 && H5Dread(ds.get(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    throw_if_corrupted(f.id(), f.path(), path, true);
    fail(f.path() + ": cannot read dataset " + path + " (file damaged?)");
  }
  if (dims_out) *dims_out = got;
  return v;
}

Id open_object(hid_t loc, const std::string& obj) {
  return Id(H5Oopen(loc, obj.c_str(), H5P_DEFAULT));
}

void write_attr_raw(hid_t loc, const std::string& obj, const std::string& name, hid_t ftype,
                    hid_t mtype, const void* data, hsize_t n, bool scalar) {
  Id o = open_object(loc, obj);
  if (!o.valid()) fail(file_name(loc) + ": no object " + obj + " for attribute " + name);
  if (H5Aexists(o.get(), name.c_str()) > 0) H5Adelete(o.get(), name.c_str());
  Id space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr));
  Id a(H5Acreate2(o.get(), name.c_str(), ftype, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!a.valid() || H5Awrite(a.get(), mtype, data) < 0)
    fail(file_name(loc) + ": cannot write attribute " + obj + "@" + name);
}

Id open_attr(const File& f, const std::string& obj, const std::string& name) {
  if (!has_attr(f, obj, name))
    fail(f.path() + ": missing attribute " + name + " on " + obj +
         " — the file is incomplete or not a pdcgm file");
  Id o = open_object(f.id(), obj);
  Id a(o.valid() ? H5Aopen(o.get(), name.c_str(), H5P_DEFAULT) : -1);
  if (!a.valid()) {
    throw_if_corrupted(f.id(), f.path(), obj, false);
    fail(f.path() + ": cannot open attribute " + obj + "@" + name + " (file damaged?)");
  }
  return a;
}

/// Reads attribute `a` (obj@name of `f`) into `buf` as `mtype`; a failure is a corrupted or
/// damaged file.
void read_attr(const File& f, hid_t a, hid_t mtype, void* buf, const std::string& obj,
               const std::string& name) {
  if (H5Aread(a, mtype, buf) >= 0) return;
  throw_if_corrupted(f.id(), f.path(), obj, false);
  fail(f.path() + ": cannot read attribute " + obj + "@" + name + " (file damaged?)");
}

}  // namespace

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

namespace {

/// Copies every attribute of the object `obj` of `src` onto `obj` of `dst`, as stored (the
/// file type serves as the memory type; variable-length strings are read into memory and
/// freed after).
void copy_attributes(const File& src, hid_t dst, const std::string& obj) {
  Id from = open_object(src.id(), obj), to = open_object(dst, obj);
  H5O_info_t info;
  if (!from.valid() || !to.valid() || H5Oget_info(from.get(), &info) < 0) {
    throw_if_corrupted(src.id(), src.path(), obj, false);
    fail(src.path() + ": cannot read the attributes of " + obj + " (file damaged?)");
  }
  for (hsize_t i = 0; i < info.num_attrs; ++i) {
    Id a(H5Aopen_by_idx(from.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT));
    Id type(a.valid() ? H5Aget_type(a.get()) : -1), space(a.valid() ? H5Aget_space(a.get()) : -1);
    const ssize_t n = a.valid() ? H5Aget_name(a.get(), 0, nullptr) : -1;
    if (!type.valid() || !space.valid() || n < 0) {
      throw_if_corrupted(src.id(), src.path(), obj, false);
      fail(src.path() + ": cannot read attribute " + std::to_string(i) + " of " + obj + " (file damaged?)");
    }
    std::string name(static_cast<std::size_t>(n), '\0');
    H5Aget_name(a.get(), name.size() + 1, name.data());
    const hssize_t count = H5Sget_simple_extent_npoints(space.get());
    std::vector<unsigned char> buf(static_cast<std::size_t>(std::max<hssize_t>(count, 1)) * H5Tget_size(type.get()));
    read_attr(src, a.get(), type.get(), buf.data(), obj, name);
    const bool vlen = H5Tdetect_class(type.get(), H5T_VLEN) > 0 || H5Tis_variable_str(type.get()) > 0;
    Id b(H5Acreate2(to.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
    const bool ok = b.valid() && H5Awrite(b.get(), type.get(), buf.data()) >= 0;
    if (vlen) H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, buf.data());
    if (!ok) fail(file_name(dst) + ": cannot write attribute " + obj + "@" + name + " (disk full?)");
  }
}

}  // namespace

void copy_live(const std::string& from, const std::string& to) {
  File src = File::open(from);
  File dst = File::create(to);
  // The objects first without their attributes, which follow one object at a time: HDF5
  // before 1.14.4 (Debian 12: 1.10.8) crashes in H5Ocopy on attributes of a variable-length
  // type stored densely — more than 8 on one object, as on /sample (HDFGroup/hdf5#2414).
  Id ocpypl(H5Pcreate(H5P_OBJECT_COPY));
  H5Pset_copy_object(ocpypl.get(), H5O_COPY_WITHOUT_ATTR_FLAG);
  // The root's links in creation order (list), so that the copy lists them alike; H5Ocopy
  // keeps the creation order of the links below (it copies their link messages).
  for (const std::string& name : list(src, "/")) {
    if (H5Ocopy(src.id(), name.c_str(), dst.id(), name.c_str(), ocpypl.get(), H5P_DEFAULT) < 0) {
      throw_if_corrupted(src.id(), src.path(), "/" + name, true);
      fail(src.path() + ": cannot copy /" + name + " into " + to + " (disk full?)");
    }
  }
  std::vector<std::string> objects{"/"};
  auto collect = [](hid_t, const char* name, const H5L_info_t* info, void* data) -> herr_t {
    if (info->type != H5L_TYPE_HARD) return 0;
    auto& list = *static_cast<std::vector<std::string>*>(data);
    list.emplace_back(1, '/');
    list.back().append(name);
    return 0;
  };
  if (H5Lvisit(src.id(), H5_INDEX_NAME, H5_ITER_INC, collect, &objects) < 0) {
    throw_if_corrupted(src.id(), src.path(), "/", false);
    fail(src.path() + ": cannot list its objects (file damaged?)");
  }
  for (const std::string& obj : objects) copy_attributes(src, dst.id(), obj);
  dst.close();
}

void write(hid_t loc, const std::string& p, const std::vector<double>& v, std::vector<hsize_t> d) { write_impl(loc, p, v.data(), d); }
void write(hid_t loc, const std::string& p, const std::vector<float>& v, std::vector<hsize_t> d) { write_impl(loc, p, v.data(), d); }
void write(hid_t loc, const std::string& p, const std::vector<int>& v, std::vector<hsize_t> d) { write_impl(loc, p, v.data(), d); }
void write(hid_t loc, const std::string& p, const std::vector<std::uint8_t>& v, std::vector<hsize_t> d) { write_impl(loc, p, v.data(), d); }
void write(hid_t loc, const std::string& p, const std::vector<std::uint32_t>& v, std::vector<hsize_t> d) { write_impl(loc, p, v.data(), d); }
void write(hid_t loc, const std::string& p, const std::vector<std::uint64_t>& v, std::vector<hsize_t> d) { write_impl(loc, p, v.data(), d); }

void write_strings(hid_t loc, const std::string& path, const std::vector<std::string>& v) {
  // Fixed-length UTF-8, NUL-padded to the longest string: HDF5 refuses the Fletcher32 filter
  // on variable-length strings ("not suitable for filters": their characters live in the
  // global heap, which carries no checksum), so only fixed-length ones come under it.
  // read_strings takes both (files written before 2026-12-24 hold variable-length ones).
  std::size_t width = 1;
  for (const auto& s : v) width = std::max(width, s.size());
  Id type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), width);
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const hsize_t n = v.size();
  std::string packed(n * width, '\0');
  for (hsize_t i = 0; i < n; ++i) std::copy(v[i].begin(), v[i].end(), packed.begin() + i * width);
  Id space(H5Screate_simple(1, &n, nullptr));
  Id lcpl = link_create_plist();
  Id dcpl = dataset_create_plist({n}, false);
  if (exists(loc, path)) H5Ldelete(loc, path.c_str(), H5P_DEFAULT);
  Id ds(H5Dcreate2(loc, path.c_str(), type.get(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT));
  if (!ds.valid() || (n > 0 && H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()) < 0))
    fail(file_name(loc) + ": cannot write dataset " + path);
}

std::vector<double> read_f8(const File& f, const std::string& p, std::vector<hsize_t> d, std::vector<hsize_t>* o) { return read_impl<double>(f, p, d, o); }
std::vector<float> read_f4(const File& f, const std::string& p, std::vector<hsize_t> d, std::vector<hsize_t>* o) { return read_impl<float>(f, p, d, o); }
std::vector<int> read_i4(const File& f, const std::string& p, std::vector<hsize_t> d, std::vector<hsize_t>* o) { return read_impl<int>(f, p, d, o); }
std::vector<std::uint8_t> read_u1(const File& f, const std::string& p, std::vector<hsize_t> d, std::vector<hsize_t>* o) { return read_impl<std::uint8_t>(f, p, d, o); }
std::vector<std::uint32_t> read_u4(const File& f, const std::string& p, std::vector<hsize_t> d, std::vector<hsize_t>* o) { return read_impl<std::uint32_t>(f, p, d, o); }
std::vector<std::uint64_t> read_u8(const File& f, const std::string& p, std::vector<hsize_t> d, std::vector<hsize_t>* o) { return read_impl<std::uint64_t>(f, p, d, o); }

std::vector<std::string> read_strings(const File& f, const std::string& path, hsize_t n) {
  Id ds = open_dataset(f, path);
  Id ftype(H5Dget_type(ds.get()));
  if (H5Tget_class(ftype.get()) != H5T_STRING)
    fail(f.path() + ": dataset " + path + " has the wrong type, expected strings");
  check_shape(f, path, ds.get(), {n});
  // Read with the file's own string type: HDF5 does not convert between ASCII and UTF-8.
  Id type(H5Tcopy(ftype.get()));
  auto read = [&](void* buf) {
    if (n == 0 || H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0) return;
    throw_if_corrupted(f.id(), f.path(), path, true);
    fail(f.path() + ": cannot read dataset " + path + " (file damaged?)");
  };
  std::vector<std::string> out;
  if (H5Tis_variable_str(ftype.get()) > 0) {
    std::vector<char*> ptr(n, nullptr);
    read(ptr.data());
    for (char* p : ptr) out.emplace_back(p ? p : "");
    if (n > 0) {
      Id space(H5Dget_space(ds.get()));
      H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, ptr.data());
    }
    return out;
  }
  const std::size_t width = H5Tget_size(ftype.get());
  std::string packed(n * width, '\0');
  read(packed.data());
  for (hsize_t i = 0; i < n; ++i) {
    const char* p = packed.data() + i * width;
    out.emplace_back(p, std::find(p, p + width, '\0'));
  }
  return out;
}

void attr(hid_t loc, const std::string& obj, const std::string& name, double v) {
  write_attr_raw(loc, obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, 1, true);
}
void attr(hid_t loc, const std::string& obj, const std::string& name, std::int64_t v) {
  write_attr_raw(loc, obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, 1, true);
}
void attr(hid_t loc, const std::string& obj, const std::string& name, const std::vector<double>& v) {
  write_attr_raw(loc, obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size(), false);
}
void attr(hid_t loc, const std::string& obj, const std::string& name, const std::string& v) {
  Id type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const char* p = v.c_str();
  write_attr_raw(loc, obj, name, type.get(), type.get(), &p, 1, true);
}

bool has_attr(const File& f, const std::string& obj, const std::string& name) {
  if (!exists(f.id(), obj)) return false;
  const htri_t found = H5Aexists_by_name(f.id(), obj.c_str(), name.c_str(), H5P_DEFAULT);
  if (found < 0) throw_if_corrupted(f.id(), f.path(), obj, false);
  return found > 0;
}

double attr_f8(const File& f, const std::string& obj, const std::string& name) {
  Id a = open_attr(f, obj, name);
  Id type(H5Aget_type(a.get()));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    fail(f.path() + ": attribute " + obj + "@" + name + " is not a number");
  double v = 0;
  read_attr(f, a.get(), H5T_NATIVE_DOUBLE, &v, obj, name);
  return v;
}

std::int64_t attr_i8(const File& f, const std::string& obj, const std::string& name) {
  Id a = open_attr(f, obj, name);
  Id type(H5Aget_type(a.get()));
  if (H5Tget_class(type.get()) != H5T_INTEGER)
    fail(f.path() + ": attribute " + obj + "@" + name + " is not an integer");
  std::int64_t v = 0;
  read_attr(f, a.get(), H5T_NATIVE_INT64, &v, obj, name);
  return v;
}

std::string attr_str(const File& f, const std::string& obj, const std::string& name) {
  Id a = open_attr(f, obj, name);
  Id ftype(H5Aget_type(a.get()));
  if (H5Tget_class(ftype.get()) != H5T_STRING)
    fail(f.path() + ": attribute " + obj + "@" + name + " is not a string");
  if (H5Tis_variable_str(ftype.get()) > 0) {
    // Read with the file's own string type: HDF5 does not convert between ASCII and UTF-8.
    char* p = nullptr;
    read_attr(f, a.get(), ftype.get(), &p, obj, name);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  std::size_t n = H5Tget_size(ftype.get());
  std::string s(n, '\0');
  read_attr(f, a.get(), ftype.get(), s.data(), obj, name);
  s.resize(std::strlen(s.c_str()));
  return s;
}

std::vector<double> attr_f8v(const File& f, const std::string& obj, const std::string& name,
                             std::size_t n) {
  Id a = open_attr(f, obj, name);
  Id space(H5Aget_space(a.get()));
  hssize_t got = H5Sget_simple_extent_npoints(space.get());
  if (got != static_cast<hssize_t>(n))
    fail(f.path() + ": attribute " + obj + "@" + name + " has " + std::to_string(got) +
         " values, expected " + std::to_string(n));
  std::vector<double> v(n);
  read_attr(f, a.get(), H5T_NATIVE_DOUBLE, v.data(), obj, name);
  return v;
}

}  // namespace pd::h5
