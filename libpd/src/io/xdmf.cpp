#include "pd/xdmf.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "geom/error.hpp"
#include "pd/atomic_output.hpp"

namespace pd {
namespace {

/// XML attribute/text escaping.
std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

/// NumberType and Precision of a DataItem.
std::string number_type(XdmfNumber n) {
  switch (n) {
    case XdmfNumber::f8: return "NumberType=\"Float\" Precision=\"8\"";
    case XdmfNumber::f4: return "NumberType=\"Float\" Precision=\"4\"";
    case XdmfNumber::i4: return "NumberType=\"Int\" Precision=\"4\"";
    case XdmfNumber::i8: return "NumberType=\"Int\" Precision=\"8\"";
    case XdmfNumber::u1: return "NumberType=\"UChar\" Precision=\"1\"";
  }
  return "";
}

/// Full precision for times, so that ParaView's time steps are the solver's.
std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void check_path(const std::string& p, const std::string& what) {
  if (p.empty() || p[0] != '/')
    throw geom::InputError("XDMF: dataset path '" + p + "' of " + what +
                           " must be absolute in the HDF5 file (start with '/')");
}

void check_attributes(const std::vector<XdmfAttribute>& attrs, std::set<std::string>& names,
                      const std::string& where) {
  for (const auto& a : attrs) {
    if (a.name.empty())
      throw geom::InputError("XDMF: an attribute of " + where + " (dataset " + a.dataset +
                             ") has no name");
    if (a.components != 1 && a.components != 3)
      throw geom::InputError("XDMF: attribute '" + a.name + "' has " +
                             std::to_string(a.components) +
                             " components; use 1 (scalar) or 3 (vector)");
    check_path(a.dataset, "attribute '" + a.name + "'");
    if (!names.insert(a.name).second)
      throw geom::InputError("XDMF: attribute '" + a.name + "' appears twice in " + where +
                             "; give each attribute of a grid its own name");
  }
}

class Writer {
 public:
  explicit Writer(const XdmfDescription& d) : d_(d), n_(std::to_string(d.num_points)) {}

  std::string data_item(const std::string& dims, XdmfNumber num, const std::string& dataset) const {
    return "<DataItem Dimensions=\"" + dims + "\" " + number_type(num) + " Format=\"HDF\">" +
           esc(d_.h5_file) + ":" + esc(dataset) + "</DataItem>";
  }

  void attribute(std::ostringstream& x, const XdmfAttribute& a, const std::string& ind) const {
    const bool vec = a.components == 3;
    x << ind << "<Attribute Name=\"" << esc(a.name) << "\" AttributeType=\""
      << (vec ? "Vector" : "Scalar") << "\" Center=\"Node\">\n"
      << ind << "  " << data_item(vec ? n_ + " 3" : n_, a.number, a.dataset) << "\n"
      << ind << "</Attribute>\n";
  }

  /// The description's Information elements.
  void information(std::ostringstream& x, const std::string& ind) const {
    for (const auto& [name, value] : d_.information)
      x << ind << "<Information Name=\"" << esc(name) << "\" Value=\"" << esc(value) << "\"/>\n";
  }

  /// One Uniform grid: topology, geometry, optional time (NaN: none), information (the top
  /// grid), static and frame attributes.
  void grid(std::ostringstream& x, const std::string& name, const XdmfFrame* frame, double time,
            bool top, const std::string& ind) const {
    x << ind << "<Grid Name=\"" << esc(name) << "\" GridType=\"Uniform\">\n";
    if (top) information(x, ind + "  ");
    if (std::isfinite(time)) x << ind << "  <Time Value=\"" << g17(time) << "\"/>\n";
    // Polyvertex: every point its own vertex cell (DESIGN §2: points, no mesh).
    if (d_.connectivity.empty()) {
      x << ind << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n_
        << "\" NodesPerElement=\"1\"/>\n";
    } else {
      x << ind << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n_
        << "\" NodesPerElement=\"1\">\n"
        << ind << "    " << data_item(n_, d_.connectivity_number, d_.connectivity) << "\n"
        << ind << "  </Topology>\n";
    }
    x << ind << "  <Geometry GeometryType=\"XYZ\">\n"
      << ind << "    " << data_item(n_ + " 3", XdmfNumber::f8, d_.geometry) << "\n"
      << ind << "  </Geometry>\n";
    for (const auto& a : d_.static_attributes) attribute(x, a, ind + "  ");
    if (frame)
      for (const auto& a : frame->attributes) attribute(x, a, ind + "  ");
    x << ind << "</Grid>\n";
  }

 private:
  const XdmfDescription& d_;
  std::string n_;
};

}  // namespace

void write_xdmf(const std::string& xmf_path, const XdmfDescription& d) {
  const std::string what = xmf_path;
  if (d.num_points == 0)
    throw geom::InputError(what + ": XDMF of 0 points; the HDF5 file holds no /points");
  if (d.h5_file.empty())
    throw geom::InputError(what + ": XDMF needs the HDF5 file name it describes");
  if (d.h5_file.find(':') != std::string::npos)
    throw geom::InputError(what + ": HDF5 file name '" + d.h5_file +
                           "' contains ':', which XDMF reads as the file:dataset separator; "
                           "rename the file");
  check_path(d.geometry, "the geometry");
  if (!d.connectivity.empty()) {
    check_path(d.connectivity, "the connectivity");
    if (d.connectivity_number != XdmfNumber::i4 && d.connectivity_number != XdmfNumber::i8)
      throw geom::InputError(what + ": the connectivity dataset must be i4 or i8");
  }
  {
    std::set<std::string> names;
    check_attributes(d.static_attributes, names, "the static attributes");
  }
  for (const auto& [name, value] : d.information)
    if (name.empty())
      throw geom::InputError(what + ": an XDMF information entry (value '" + value + "') has no name");
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    const auto& f = d.frames[k];
    if (!std::isfinite(f.time))
      throw geom::InputError(what + ": frame " + std::to_string(k) + " has a non-finite time");
    if (k > 0 && !(f.time > d.frames[k - 1].time))
      throw geom::InputError(what + ": frame " + std::to_string(k) + " time " + g17(f.time) +
                             " s does not follow frame " + std::to_string(k - 1) + " time " +
                             g17(d.frames[k - 1].time) +
                             " s; frame times must increase strictly");
    std::set<std::string> names;
    for (const auto& a : d.static_attributes) names.insert(a.name);
    check_attributes(f.attributes, names, "frame " + std::to_string(k));
  }

  const Writer w(d);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<!-- pdcgm material points; open in ParaView with the XDMF Reader -->\n"
    << "<Xdmf Version=\"2.0\">\n"
    << "  <Domain>\n";
  if (d.frames.empty()) {
    w.grid(x, d.name, nullptr, d.time, true, "    ");
  } else {
    x << "    <Grid Name=\"" << esc(d.name)
      << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    w.information(x, "      ");
    for (std::size_t k = 0; k < d.frames.size(); ++k)
      w.grid(x, d.name + " " + std::to_string(k), &d.frames[k], d.frames[k].time, false, "      ");
    x << "    </Grid>\n";
  }
  x << "  </Domain>\n"
    << "</Xdmf>\n";
  write_file_atomic(xmf_path, x.str());
}

}  // namespace pd
