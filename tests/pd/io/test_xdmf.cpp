#include <gtest/gtest.h>
#include <hdf5.h>

#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/xdmf.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

// ---- A minimal XML reader: enough to check that the output is well formed and to walk it.
struct Node {
  std::string tag;
  std::vector<std::pair<std::string, std::string>> attrs;
  std::string text;
  std::vector<std::unique_ptr<Node>> kids;

  std::string attr(const std::string& k) const {
    for (const auto& [a, v] : attrs)
      if (a == k) return v;
    return "";
  }
  std::vector<const Node*> children(const std::string& t) const {
    std::vector<const Node*> out;
    for (const auto& k : kids)
      if (k->tag == t) out.push_back(k.get());
    return out;
  }
};

std::string unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const auto end = s.find(';', i);
    if (end == std::string::npos) throw std::runtime_error("bad entity");
    const std::string e = s.substr(i + 1, end - i - 1);
    if (e == "amp") out += '&';
    else if (e == "lt") out += '<';
    else if (e == "gt") out += '>';
    else if (e == "quot") out += '"';
    else if (e == "apos") out += '\'';
    else throw std::runtime_error("unknown entity &" + e + ";");
    i = end;
  }
  return out;
}

/// Parses one document; throws std::runtime_error when it is not well formed.
class XmlReader {
 public:
  explicit XmlReader(std::string s) : s_(std::move(s)) {}

  std::unique_ptr<Node> document() {
    skip_misc();
    auto root = element();
    skip_misc();
    if (i_ != s_.size()) throw std::runtime_error("content after the root element");
    return root;
  }

 private:
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool starts(const char* p) const { return s_.compare(i_, std::strlen(p), p) == 0; }
  void skip_to(const char* end) {
    const auto e = s_.find(end, i_);
    if (e == std::string::npos) throw std::runtime_error(std::string("missing ") + end);
    i_ = e + std::strlen(end);
  }
  /// Prolog, doctype, comments, blanks.
  void skip_misc() {
    for (;;) {
      ws();
      if (starts("<?")) skip_to("?>");
      else if (starts("<!--")) skip_to("-->");
      else if (starts("<!DOCTYPE")) skip_to(">");
      else return;
    }
  }
  std::string name() {
    const std::size_t a = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) ||
                              s_[i_] == '_' || s_[i_] == ':' || s_[i_] == '-'))
      ++i_;
    if (a == i_) throw std::runtime_error("expected a name at " + std::to_string(a));
    return s_.substr(a, i_ - a);
  }
  std::unique_ptr<Node> element() {
    if (!starts("<")) throw std::runtime_error("expected '<' at " + std::to_string(i_));
    ++i_;
    auto n = std::make_unique<Node>();
    n->tag = name();
    for (;;) {
      ws();
      if (starts("/>")) {
        i_ += 2;
        return n;
      }
      if (starts(">")) {
        ++i_;
        break;
      }
      const std::string k = name();
      ws();
      if (!starts("=")) throw std::runtime_error("attribute " + k + " without '='");
      ++i_;
      ws();
      if (!starts("\"")) throw std::runtime_error("attribute " + k + " not quoted");
      const auto e = s_.find('"', i_ + 1);
      if (e == std::string::npos) throw std::runtime_error("unterminated attribute " + k);
      const std::string raw = s_.substr(i_ + 1, e - i_ - 1);
      if (raw.find('<') != std::string::npos) throw std::runtime_error("'<' in attribute");
      for (const auto& [a, v] : n->attrs)
        if (a == k) throw std::runtime_error("attribute " + k + " twice");
      n->attrs.emplace_back(k, unescape(raw));
      i_ = e + 1;
    }
    for (;;) {
      const auto lt = s_.find('<', i_);
      if (lt == std::string::npos) throw std::runtime_error("unclosed <" + n->tag + ">");
      n->text += unescape(s_.substr(i_, lt - i_));
      i_ = lt;
      if (starts("<!--")) {
        skip_to("-->");
      } else if (starts("</")) {
        i_ += 2;
        const std::string close = name();
        if (close != n->tag)
          throw std::runtime_error("</" + close + "> closes <" + n->tag + ">");
        ws();
        if (!starts(">")) throw std::runtime_error("bad closing tag");
        ++i_;
        return n;
      } else {
        n->kids.push_back(element());
      }
    }
  }
  std::string s_;
  std::size_t i_ = 0;
};

std::unique_ptr<Node> parse_file(const fs::path& p) { return XmlReader(test::read_file(p)).document(); }

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// ---- A small result file written with the HDF5 C API, as the schema lays it out.
constexpr hsize_t kN = 5;

void write_dataset(hid_t file, const std::string& path, hid_t type, int rank, const void* data) {
  const hsize_t dims[2] = {kN, 3};
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t d = H5Dcreate2(file, path.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(d);
  H5Pclose(lcpl);
  H5Sclose(space);
}

void write_result_h5(const fs::path& p, int frames) {
  const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<double> x(kN * 3, 0.1), s(kN, 1.0);
  std::vector<int> body(kN, 0), index{0, 1, 2, 3, 4};
  std::vector<unsigned char> surface(kN, 1);
  write_dataset(f, "/points/x", H5T_NATIVE_DOUBLE, 2, x.data());
  write_dataset(f, "/points/volume", H5T_NATIVE_DOUBLE, 1, s.data());
  write_dataset(f, "/points/body", H5T_NATIVE_INT32, 1, body.data());
  write_dataset(f, "/points/surface", H5T_NATIVE_UINT8, 1, surface.data());
  write_dataset(f, "/points/index", H5T_NATIVE_INT32, 1, index.data());
  for (int k = 0; k < frames; ++k) {
    const std::string g = "/frames/" + std::to_string(k) + "/";
    write_dataset(f, g + "u", H5T_NATIVE_DOUBLE, 2, x.data());
    write_dataset(f, g + "v", H5T_NATIVE_DOUBLE, 2, x.data());
    write_dataset(f, g + "damage", H5T_NATIVE_DOUBLE, 1, s.data());
    write_dataset(f, g + "contact_force", H5T_NATIVE_DOUBLE, 2, x.data());
  }
  write_dataset(f, "/peak/damage", H5T_NATIVE_DOUBLE, 1, s.data());
  H5Fclose(f);
}

/// Checks that a DataItem names a dataset of the HDF5 file (relative to the .xmf's folder)
/// whose shape and element type are the ones the DataItem states.
void expect_item_matches_h5(const Node& item, const fs::path& xmf_dir) {
  const std::string ref = trimmed(item.text);
  const auto colon = ref.find(':');
  ASSERT_NE(colon, std::string::npos) << ref;
  const fs::path h5 = xmf_dir / ref.substr(0, colon);
  const std::string path = ref.substr(colon + 1);
  EXPECT_EQ(item.attr("Format"), "HDF");
  const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0) << h5;
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  ASSERT_GE(d, 0) << path << " is not in " << h5;
  const hid_t space = H5Dget_space(d);
  hsize_t dims[4] = {0, 0, 0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  std::string shape;
  for (int r = 0; r < rank; ++r) {
    if (r) shape += ' ';
    shape += std::to_string(dims[r]);
  }
  EXPECT_EQ(item.attr("Dimensions"), shape) << path;
  const hid_t type = H5Dget_type(d);
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  const std::string nt = item.attr("NumberType");
  EXPECT_EQ(item.attr("Precision"), std::to_string(size)) << path;
  if (cls == H5T_FLOAT) {
    EXPECT_EQ(nt, "Float") << path;
  } else {
    ASSERT_EQ(cls, H5T_INTEGER) << path;
    EXPECT_EQ(nt, H5Tget_sign(type) == H5T_SGN_NONE ? "UChar" : "Int") << path;
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

pd::XdmfDescription result_description(int frames) {
  pd::XdmfDescription d;
  d.h5_file = "result.h5";
  d.num_points = kN;
  d.static_attributes = {{"body", "/points/body", 1, pd::XdmfNumber::i4},
                         {"volume", "/points/volume", 1, pd::XdmfNumber::f8},
                         {"surface", "/points/surface", 1, pd::XdmfNumber::u1}};
  for (int k = 0; k < frames; ++k) {
    const std::string g = "/frames/" + std::to_string(k) + "/";
    pd::XdmfFrame f;
    f.time = 1e-4 * (k + 1) / 3.0;  // needs all 17 digits to come back exactly
    f.attributes = {{"u", g + "u", 3},
                    {"v", g + "v", 3},
                    {"damage", g + "damage", 1},
                    {"contact_force", g + "contact_force", 3}};
    d.frames.push_back(f);
  }
  return d;
}

bool xmllint_available() { return std::system("xmllint --version > /dev/null 2>&1") == 0; }

/// A description of the result file `name` in `dir`, written first with `frames` frames:
/// its kN points, no attributes yet.
pd::XdmfDescription description_of(const fs::path& dir, const std::string& name, int frames) {
  write_result_h5(dir / name, frames);
  pd::XdmfDescription d;
  d.h5_file = name;
  d.num_points = kN;
  return d;
}

}  // namespace

TEST(Xdmf, TemporalCollectionMatchesTheHdf5File) {
  const auto dir = test::scratch_dir("xdmf_temporal");
  const int frames = 3;
  write_result_h5(dir / "result.h5", frames);
  const auto d = result_description(frames);
  const auto xmf = dir / "result.xmf";
  pd::write_xdmf(xmf.string(), d);
  EXPECT_FALSE(fs::exists(dir / "result.xmf.tmp"));

  const auto root = parse_file(xmf);
  EXPECT_EQ(root->tag, "Xdmf");
  EXPECT_EQ(root->attr("Version"), "2.0");
  const auto domains = root->children("Domain");
  ASSERT_EQ(domains.size(), 1u);
  const auto top = domains[0]->children("Grid");
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0]->attr("GridType"), "Collection");
  EXPECT_EQ(top[0]->attr("CollectionType"), "Temporal");
  const auto grids = top[0]->children("Grid");
  ASSERT_EQ(grids.size(), std::size_t(frames));
  for (int k = 0; k < frames; ++k) {
    SCOPED_TRACE(k);
    const Node& g = *grids[std::size_t(k)];
    EXPECT_EQ(g.attr("GridType"), "Uniform");
    ASSERT_EQ(g.children("Time").size(), 1u);
    EXPECT_EQ(std::strtod(g.children("Time")[0]->attr("Value").c_str(), nullptr),
              d.frames[std::size_t(k)].time);  // %.17g: exact
    const auto topo = g.children("Topology");
    ASSERT_EQ(topo.size(), 1u);
    EXPECT_EQ(topo[0]->attr("TopologyType"), "Polyvertex");
    EXPECT_EQ(topo[0]->attr("NumberOfElements"), std::to_string(kN));
    EXPECT_TRUE(topo[0]->kids.empty());  // XDMF 2 default connectivity
    const auto geo = g.children("Geometry");
    ASSERT_EQ(geo.size(), 1u);
    EXPECT_EQ(geo[0]->attr("GeometryType"), "XYZ");
    ASSERT_EQ(geo[0]->children("DataItem").size(), 1u);
    EXPECT_EQ(trimmed(geo[0]->children("DataItem")[0]->text), "result.h5:/points/x");
    expect_item_matches_h5(*geo[0]->children("DataItem")[0], dir);
    // Static attributes then the frame's, each pointing at its dataset.
    const auto attrs = g.children("Attribute");
    ASSERT_EQ(attrs.size(), 7u);
    std::vector<std::string> names, paths;
    for (const Node* a : attrs) {
      names.push_back(a->attr("Name"));
      EXPECT_EQ(a->attr("Center"), "Node");
      ASSERT_EQ(a->children("DataItem").size(), 1u);
      const Node& item = *a->children("DataItem")[0];
      paths.push_back(trimmed(item.text));
      EXPECT_EQ(a->attr("AttributeType"),
                item.attr("Dimensions") == std::to_string(kN) + " 3" ? "Vector" : "Scalar");
      expect_item_matches_h5(item, dir);
    }
    const std::string f = "result.h5:/frames/" + std::to_string(k) + "/";
    EXPECT_EQ(names, (std::vector<std::string>{"body", "volume", "surface", "u", "v", "damage",
                                               "contact_force"}));
    EXPECT_EQ(paths, (std::vector<std::string>{"result.h5:/points/body", "result.h5:/points/volume",
                                               "result.h5:/points/surface", f + "u", f + "v",
                                               f + "damage", f + "contact_force"}));
  }
  if (xmllint_available()) {
    EXPECT_EQ(std::system(("xmllint --noout '" + xmf.string() + "'").c_str()), 0);
  }
}

TEST(Xdmf, SnapshotIsOneUniformGridWithoutTime) {
  const auto dir = test::scratch_dir("xdmf_snapshot");
  pd::XdmfDescription d = description_of(dir, "peak.h5", 0);
  d.name = "damage at peak";
  d.connectivity = "/points/index";
  d.static_attributes = {{"damage", "/peak/damage", 1}, {"body", "/points/body", 1, pd::XdmfNumber::i4}};
  const auto xmf = dir / "peak.xmf";
  pd::write_xdmf(xmf.string(), d);
  const auto root = parse_file(xmf);
  const auto grids = root->children("Domain")[0]->children("Grid");
  ASSERT_EQ(grids.size(), 1u);
  EXPECT_EQ(grids[0]->attr("GridType"), "Uniform");
  EXPECT_EQ(grids[0]->attr("Name"), "damage at peak");
  EXPECT_TRUE(grids[0]->children("Time").empty());
  EXPECT_TRUE(grids[0]->children("Grid").empty());
  // The connectivity dataset is the topology's DataItem.
  const auto topo = grids[0]->children("Topology");
  ASSERT_EQ(topo.size(), 1u);
  ASSERT_EQ(topo[0]->children("DataItem").size(), 1u);
  expect_item_matches_h5(*topo[0]->children("DataItem")[0], dir);
  const auto attrs = grids[0]->children("Attribute");
  ASSERT_EQ(attrs.size(), 2u);
  EXPECT_EQ(trimmed(attrs[0]->children("DataItem")[0]->text), "peak.h5:/peak/damage");
  for (const Node* a : attrs) expect_item_matches_h5(*a->children("DataItem")[0], dir);
  if (xmllint_available()) {
    EXPECT_EQ(std::system(("xmllint --noout '" + xmf.string() + "'").c_str()), 0);
  }
}

// The report's snapshots say what they show: the frame's time as the grid's Time (ParaView's
// time display) and (name, value) Information elements before it (XDMF 2 order).
TEST(Xdmf, SnapshotCarriesItsTimeAndInformation) {
  const auto dir = test::scratch_dir("xdmf_snapshot_time");
  pd::XdmfDescription d = description_of(dir, "r.h5", 1);
  d.static_attributes = {{"damage", "/frames/0/damage", 1}};
  d.time = 1.25e-4;
  d.information = {{"step", "1234"}, {"strain", "0.00142 <peak>"}};
  const auto xmf = dir / "r.xmf";
  pd::write_xdmf(xmf.string(), d);
  const auto root = parse_file(xmf);
  const Node& g = *root->children("Domain")[0]->children("Grid")[0];
  ASSERT_EQ(g.children("Time").size(), 1u);
  EXPECT_EQ(std::stod(g.children("Time")[0]->attr("Value")), 1.25e-4);
  const auto info = g.children("Information");
  ASSERT_EQ(info.size(), 2u);
  EXPECT_EQ(info[0]->attr("Name"), "step");
  EXPECT_EQ(info[0]->attr("Value"), "1234");
  EXPECT_EQ(info[1]->attr("Value"), "0.00142 <peak>");  // escaped and read back
  d.information = {{"", "x"}};
  EXPECT_THROW(pd::write_xdmf(xmf.string(), d), geom::InputError);
}

TEST(Xdmf, NamesAreEscaped) {
  const auto dir = test::scratch_dir("xdmf_escape");
  pd::XdmfDescription d;
  d.h5_file = "a&b <1>.h5";
  d.num_points = 2;
  d.name = "\"quoted\" & 'single'";
  d.static_attributes = {{"σ<x>&y", "/points/body", 1, pd::XdmfNumber::i4}};
  const auto xmf = dir / "e.xmf";
  pd::write_xdmf(xmf.string(), d);
  const auto root = parse_file(xmf);
  const Node& g = *root->children("Domain")[0]->children("Grid")[0];
  EXPECT_EQ(g.attr("Name"), d.name);
  EXPECT_EQ(g.children("Attribute")[0]->attr("Name"), "σ<x>&y");
  EXPECT_EQ(trimmed(g.children("Geometry")[0]->children("DataItem")[0]->text),
            "a&b <1>.h5:/points/x");
}

TEST(Xdmf, BadDescriptionsAreNamedErrors) {
  const auto dir = test::scratch_dir("xdmf_errors");
  const std::string xmf = (dir / "r.xmf").string();
  auto d = result_description(2);
  d.num_points = 0;
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_xdmf(xmf, d); }), "0 points"));
  d = result_description(2);
  d.h5_file = "C:result.h5";
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_xdmf(xmf, d); }), "contains ':'"));
  d = result_description(2);
  d.h5_file = "";
  EXPECT_FALSE(test::input_error_of([&] { pd::write_xdmf(xmf, d); }).empty());
  d = result_description(2);
  d.frames[1].attributes[0].dataset = "frames/1/u";
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_xdmf(xmf, d); }), "must be absolute"));
  d = result_description(2);
  d.frames[1].attributes[1].name = "body";  // clashes with a static attribute
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_xdmf(xmf, d); }), "'body' appears twice"));
  d = result_description(2);
  d.frames[0].attributes[0].components = 2;
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_xdmf(xmf, d); }), "2 components"));
  d = result_description(2);
  d.frames[1].time = d.frames[0].time;
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_xdmf(xmf, d); }), "increase strictly"));
  d = result_description(2);
  d.static_attributes[0].name = "";
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_xdmf(xmf, d); }), "has no name"));
  d = result_description(2);
  d.connectivity = "/points/index";
  d.connectivity_number = pd::XdmfNumber::f8;
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_xdmf(xmf, d); }), "i4 or i8"));
  EXPECT_FALSE(fs::exists(xmf));  // nothing written on error
  EXPECT_TRUE(test::contains(test::input_error_of([&] {
                    pd::write_xdmf((dir / "no/such/dir/r.xmf").string(), result_description(1));
                  }),
                  "cannot write"));
}
