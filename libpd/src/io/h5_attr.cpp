// Attributes of the HDF5 wrapper (h5.hpp): numbers, strings and number lists on any object.
#include "h5.hpp"

#include <cstring>

#include "h5_detail.hpp"

namespace pd::h5 {

namespace detail {

Id open_object(hid_t loc, const std::string& obj) {
  return Id(H5Oopen(loc, obj.c_str(), H5P_DEFAULT));
}

void read_attr(const File& f, hid_t a, hid_t mtype, void* buf, const std::string& obj,
               const std::string& name) {
  if (H5Aread(a, mtype, buf) >= 0) return;
  throw_if_corrupted(f.id(), f.path(), obj, false);
  fail(f.path() + ": cannot read attribute " + obj + "@" + name + " (file damaged?)");
}

}  // namespace detail

namespace {

// The wrapper's shared helpers (h5_detail.hpp).
using namespace detail;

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

}  // namespace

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
