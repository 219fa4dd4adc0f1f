// Datasets of the HDF5 wrapper (h5.hpp): typed, chunked with a Fletcher32 checksum, and strings.
#include "h5.hpp"

#include <algorithm>
#include <sstream>
#include <type_traits>

#include "h5_detail.hpp"

namespace pd::h5 {

namespace {

// The wrapper's shared helpers (h5_detail.hpp).
using namespace detail;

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

}  // namespace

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

}  // namespace pd::h5
