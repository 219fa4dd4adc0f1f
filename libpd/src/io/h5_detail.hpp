#pragma once
/// @file h5_detail.hpp (private)
/// What the HDF5 wrapper's sources (h5*.cpp) share: the error messages of a failed call and
/// the property lists every link and dataset is made with.
#include <string>
#include <vector>

#include "h5.hpp"

namespace pd::h5::detail {

[[noreturn]] void fail(const std::string& msg);

/// After an HDF5 call on `object` in the file `path` (open as `loc`) failed: throws "the file
/// is corrupted" where a checksum failed, and returns otherwise, for the caller's own message.
/// `raw`: the call read the dataset's data (its Fletcher32 checksum), else the file's
/// metadata (object headers, links, attributes; `object` empty: the superblock).
void throw_if_corrupted(hid_t loc, const std::string& path, const std::string& object, bool raw);

/// The name of the file open as `loc` ("?" where HDF5 does not know it).
std::string file_name(hid_t loc);

/// Link creation properties that create missing parent groups.
Id link_create_plist();

Id open_object(hid_t loc, const std::string& obj);

/// Reads attribute `a` (obj@name of `f`) into `buf` as `mtype`; a failure is a corrupted or
/// damaged file.
void read_attr(const File& f, hid_t a, hid_t mtype, void* buf, const std::string& obj,
               const std::string& name);

}  // namespace pd::h5::detail
