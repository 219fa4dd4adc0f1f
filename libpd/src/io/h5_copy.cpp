// copy_live of the HDF5 wrapper (h5.hpp): a file's live objects and attributes into a new file.
#include "h5.hpp"

#include <algorithm>

#include "h5_detail.hpp"

namespace pd::h5 {

namespace {

// The wrapper's shared helpers (h5_detail.hpp).
using namespace detail;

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

}  // namespace pd::h5
