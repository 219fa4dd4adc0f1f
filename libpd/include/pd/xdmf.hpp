#pragma once
/// @file xdmf.hpp
/// XDMF sidecar (`result.xmf`) that lets ParaView open the material points of a pdcgm HDF5
/// file (DESIGN.md §2): the points as a Polyvertex grid, geometry /points/x, point attributes
/// read from datasets of the HDF5 file, one grid per output frame in a temporal collection.
///
/// The file is XDMF 2 (ParaView's "XDMF Reader"). Without a connectivity dataset the XDMF 2
/// library numbers the Polyvertex cells 0..N−1 itself (XdmfTopology::Update, "default
/// connectivity"). ParaView's Xdmf3 readers build no cells then (vtkXdmf3DataSet::CopyShape
/// counts cells from the connectivity array): they load the points and their attributes, which
/// the "Point Gaussian" representation draws; XdmfDescription::connectivity names a dataset
/// holding 0..N−1 for readers that need cells.
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pd {

/// Element type of an HDF5 dataset, in the schema's notation (DESIGN.md §2).
enum class XdmfNumber { f8, f4, i4, i8, u1 };

/// One point attribute: an HDF5 dataset of N rows.
struct XdmfAttribute {
  std::string name;      ///< name shown in ParaView, e.g. "damage"
  std::string dataset;   ///< absolute path in the HDF5 file, e.g. "/frames/3/damage"
  int components = 1;    ///< 1 (scalar, dataset [N]) or 3 (vector, dataset [N,3])
  XdmfNumber number = XdmfNumber::f8;  ///< element type of the dataset
};

/// One output frame: a time and the attributes that change with it.
struct XdmfFrame {
  double time = 0;                        ///< t [s] (the frame's attribute t)
  std::vector<XdmfAttribute> attributes;  ///< e.g. u, v, damage, contact_force of /frames/<k>
};

/// What the .xmf describes. All datasets live in one HDF5 file.
struct XdmfDescription {
  /// The HDF5 file as the .xmf refers to it: relative to the .xmf's folder, e.g. "result.h5"
  /// (so the pair can be moved together). Must not contain ':' (XDMF's file:dataset separator).
  std::string h5_file;
  std::size_t num_points = 0;          ///< N, rows of /points/x
  std::string geometry = "/points/x";  ///< dataset of the positions [N,3] f8 [m]
  /// Optional dataset [N] (i4 or i8, values 0..N−1) used as the Polyvertex connectivity; empty:
  /// none (see the file comment).
  std::string connectivity;
  XdmfNumber connectivity_number = XdmfNumber::i4;  ///< element type of `connectivity`
  /// Attributes shared by every frame, e.g. body (i4), volume (f8), surface (u1) of /points.
  std::vector<XdmfAttribute> static_attributes;
  /// Frames, times strictly increasing. Empty: a single snapshot (one grid with the static
  /// attributes only, e.g. damage at the peak stored as a dataset of its own).
  std::vector<XdmfFrame> frames;
  std::string name = "points";  ///< grid name shown in ParaView
  /// A single snapshot's time t [s] (written as its grid's Time, which ParaView shows); NaN:
  /// none. Ignored when there are frames (each has its own).
  double time = std::numeric_limits<double>::quiet_NaN();
  /// (name, value) pairs written as XDMF Information elements of the top grid, e.g.
  /// {"step", "1234"}: what the file shows, for a reader of the .xmf.
  std::vector<std::pair<std::string, std::string>> information;
};

/// Writes the XDMF file (to `xmf_path`.tmp, then renamed).
///
/// Frames become a temporal collection of Uniform grids (Polyvertex topology, XYZ geometry),
/// each with the static attributes and its own; no frames give one Uniform grid, with a Time
/// where XdmfDescription::time is finite.
/// @param[in] xmf_path  output, e.g. "report/result.xmf"
/// @param[in] d         what to describe
/// @throws geom::InputError for N = 0, an empty or ':'-holding h5_file, a dataset path not
///   starting with '/', an attribute without a name, with components other than 1 or 3, or
///   named twice in one grid, non-finite or non-increasing frame times, an information entry
///   without a name, or a file that cannot be written
void write_xdmf(const std::string& xmf_path, const XdmfDescription& d);

}  // namespace pd
