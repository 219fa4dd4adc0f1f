#include "pd/result_file.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "geom/error.hpp"
#include "h5.hpp"
#include "model_io.hpp"
#include "pd/atomic_output.hpp"
#include "pd/xdmf.hpp"

namespace pd {

namespace fs = std::filesystem;

std::size_t History::column(const std::string& name) {
  auto it = std::find(columns.begin(), columns.end(), name);
  if (it != columns.end()) return static_cast<std::size_t>(it - columns.begin());
  columns.push_back(name);
  values.emplace_back(rows(), 0.0);
  return columns.size() - 1;
}

const std::vector<double>& History::at(const std::string& name) const {
  auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end())
    throw geom::InputError("history has no column '" + name + "'");
  return values[static_cast<std::size_t>(it - columns.begin())];
}

void History::append(const std::vector<std::pair<std::string, double>>& row) {
  const std::size_t r = rows();
  for (const auto& [name, value] : row) {
    std::size_t c = column(name);
    values[c].resize(r, 0.0);
    values[c].push_back(value);
  }
  for (auto& col : values) col.resize(r + 1, 0.0);
}

namespace {

void write_history(hid_t f, const History& h, const Summary& s) {
  h5::remove(f, "/history");
  h5::group(f, "/history");
  for (std::size_t c = 0; c < h.columns.size(); ++c)
    h5::write(f, "/history/" + h.columns[c], h.values[c], {h.values[c].size()});
  for (const auto& [k, v] : s.numbers) h5::attr(f, "/history", k, v);
  for (const auto& [k, v] : s.texts) h5::attr(f, "/history", k, v);
}

void write_state(hid_t f, const CheckpointState& st) {
  h5::remove(f, "/state");
  h5::group(f, "/state");
  for (const auto& [k, v] : st.f8) h5::write(f, "/state/f8/" + k, v, {v.size()});
  for (const auto& [k, v] : st.u1) h5::write(f, "/state/u1/" + k, v, {v.size()});
  for (const auto& [k, v] : st.u8) h5::write(f, "/state/u8/" + k, v, {v.size()});
}

}  // namespace

struct ResultWriter::Impl {
  std::unique_ptr<AtomicOutput> out;
  h5::File file;
  std::size_t n = 0;                   // points
  std::vector<double> times;           // t of each frame, for the XDMF sidecar
  std::vector<bool> has_contact_force; // per frame

  /// Replaces the temporary file by a copy of its live objects (h5::copy_live), shedding the
  /// space of deleted ones; the file is closed meanwhile (write_checkpoint says why) and
  /// open again after, also when the copy fails.
  void compact() {
    const std::string temp = out->temp_path();
    file.close();
    try {
      AtomicOutput copy(temp);
      h5::copy_live(temp, copy.temp_path());
      copy.commit();
    } catch (...) {
      file = h5::File::open(temp, true);
      throw;
    }
    file = h5::File::open(temp, true);
  }
};

namespace {

/// Polyvertex connectivity 0..N−1 for ParaView's Xdmf3 readers (see xdmf.hpp).
void write_point_index(hid_t f, std::size_t n) {
  std::vector<int> index(n);
  for (std::size_t i = 0; i < n; ++i) index[i] = static_cast<int>(i);
  h5::write(f, "/points/index", index, {n});
}

}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  fs::path p(h5_path);
  return (p.parent_path() / p.stem()).string() + ".xmf";
}

ResultWriter::ResultWriter(const std::string& path, const Model& sample, const std::string& creator)
    : impl_(std::make_unique<Impl>()) {
  impl_->out = std::make_unique<AtomicOutput>(path);
  impl_->file = h5::File::create(impl_->out->temp_path());
  Model m = sample;
  m.info.stage = Stage::result;
  m.info.creator = creator;
  m.info.created.clear();
  detail::write_model_into(impl_->file, m);
  h5::group(impl_->file.id(), "/frames");
  impl_->n = m.points.size();
  write_point_index(impl_->file.id(), impl_->n);
  impl_->file.flush();
}

std::unique_ptr<ResultWriter> ResultWriter::resume(const std::string& path,
                                                   const std::string& checkpoint,
                                                   const std::string& creator) {
  std::unique_ptr<ResultWriter> w(new ResultWriter());
  w->impl_ = std::make_unique<Impl>();
  ResultData d = read_result(checkpoint);
  if (!d.has_state)
    throw geom::InputError(checkpoint + ": holds no /state — it is a finished result, not a "
                           "checkpoint; restart from the file given to --checkpoint");
  w->impl_->out = std::make_unique<AtomicOutput>(path);
  fs::copy_file(checkpoint, w->impl_->out->temp_path(), fs::copy_options::overwrite_existing);
  w->impl_->file = h5::File::open(w->impl_->out->temp_path(), true);
  const hid_t f = w->impl_->file.id();
  h5::remove(f, "/state");
  h5::remove(f, "/history");
  h5::attr(f, "/", "creator", creator);
  // Without the checkpoint's /state and /history: a continued run's file is the size of the
  // uninterrupted run's.
  w->impl_->compact();
  w->impl_->n = d.model.points.size();
  w->frames_ = d.frame_steps.size();
  w->impl_->times = d.frame_times;
  for (std::size_t k = 0; k < w->frames_; ++k)
    w->impl_->has_contact_force.push_back(
        h5::exists(f, "/frames/" + std::to_string(k) + "/contact_force"));
  return w;
}

ResultWriter::~ResultWriter() = default;

namespace {

// Writes frame `fr` into group `g` (which must not exist) of a file of N points.
void write_frame_group(hid_t f, const std::string& g, const Frame& fr, hsize_t N) {
  auto need = [&](const std::vector<double>& a, std::size_t w, const char* name) {
    if (a.size() != w * N)
      throw geom::InputError(std::string("frame field ") + name + " has " +
                             std::to_string(a.size()) + " values, expected " +
                             std::to_string(w * N));
  };
  need(fr.u, 3, "u");
  need(fr.v, 3, "v");
  need(fr.damage, 1, "damage");
  if (!fr.contact_force.empty()) need(fr.contact_force, 3, "contact_force");
  h5::group(f, g);
  h5::write(f, g + "/u", fr.u, {N, 3});
  h5::write(f, g + "/v", fr.v, {N, 3});
  h5::write(f, g + "/damage", fr.damage, {N});
  if (!fr.contact_force.empty()) h5::write(f, g + "/contact_force", fr.contact_force, {N, 3});
  h5::attr(f, g, "t", fr.t);
  h5::attr(f, g, "step", static_cast<std::int64_t>(fr.step));
}

}  // namespace

void ResultWriter::write_frame(const Frame& fr) {
  write_frame_group(impl_->file.id(), "/frames/" + std::to_string(frames_), fr, impl_->n);
  impl_->file.flush();
  impl_->times.push_back(fr.t);
  impl_->has_contact_force.push_back(!fr.contact_force.empty());
  ++frames_;
}

void ResultWriter::insert_frame(const Frame& fr) {
  auto& times = impl_->times;
  const auto at = std::lower_bound(times.begin(), times.end(), fr.t);
  if (at != times.end() && *at == fr.t) return;
  const std::size_t p = static_cast<std::size_t>(at - times.begin());
  if (p == frames_) return write_frame(fr);
  const hid_t f = impl_->file.id();
  // Renumber the later frames from the last down, so that no name is taken twice.
  for (std::size_t k = frames_; k-- > p;) {
    const std::string from = "/frames/" + std::to_string(k), to = "/frames/" + std::to_string(k + 1);
    if (H5Lmove(f, from.c_str(), f, to.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
      throw std::runtime_error(impl_->out->temp_path() + ": could not renumber " + from + " to " + to);
  }
  write_frame_group(f, "/frames/" + std::to_string(p), fr, impl_->n);
  impl_->file.flush();
  times.insert(times.begin() + static_cast<std::ptrdiff_t>(p), fr.t);
  impl_->has_contact_force.insert(impl_->has_contact_force.begin() + static_cast<std::ptrdiff_t>(p),
                                  !fr.contact_force.empty());
  ++frames_;
}

void ResultWriter::drop_frames(const std::vector<std::size_t>& positions) {
  for (std::size_t j = 0; j < positions.size(); ++j)
    if (positions[j] >= frames_ || (j > 0 && positions[j] <= positions[j - 1]))
      throw geom::InputError(impl_->out->temp_path() + ": cannot drop frame " + std::to_string(positions[j]) +
                             " of " + std::to_string(frames_) + " (positions must ascend, each below the count)");
  if (positions.empty()) return;
  const hid_t f = impl_->file.id();
  auto frame = [](std::size_t k) { return "/frames/" + std::to_string(k); };
  for (std::size_t k : positions)
    if (H5Ldelete(f, frame(k).c_str(), H5P_DEFAULT) < 0)
      throw geom::InputError(impl_->out->temp_path() + ": could not delete " + frame(k));
  // Renumber the kept frames upwards: frame k moves to its rank j ≤ k among the kept, a name
  // that a dropped frame or a kept one moved before it has just freed.
  std::vector<double> times;
  std::vector<bool> contact;
  std::size_t next_drop = 0;
  for (std::size_t k = 0; k < frames_; ++k) {
    if (next_drop < positions.size() && positions[next_drop] == k) {
      ++next_drop;
      continue;
    }
    const std::size_t j = times.size();
    if (j != k && H5Lmove(f, frame(k).c_str(), f, frame(j).c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
      throw geom::InputError(impl_->out->temp_path() + ": could not renumber " + frame(k) + " to " + frame(j));
    times.push_back(impl_->times[k]);
    contact.push_back(impl_->has_contact_force[k]);
  }
  impl_->times = std::move(times);
  impl_->has_contact_force = std::move(contact);
  frames_ = impl_->times.size();
  impl_->compact();
}

void ResultWriter::write_checkpoint(const std::string& checkpoint, const History& h,
                                    const Summary& s, const CheckpointState& state) {
  // The output is closed while it is copied and opened again after: HDF5 1.10's file format
  // (h5.cpp) marks a file open for writing in its superblock and refuses to open a copy that
  // carries the mark.
  const std::string temp = impl_->out->temp_path();
  impl_->file.close();
  AtomicOutput out(checkpoint);
  try {
    fs::copy_file(temp, out.temp_path(), fs::copy_options::overwrite_existing);
  } catch (...) {
    impl_->file = h5::File::open(temp, true);
    throw;
  }
  impl_->file = h5::File::open(temp, true);
  {
    h5::File c = h5::File::open(out.temp_path(), true);
    write_history(c.id(), h, s);
    write_state(c.id(), state);
    c.close();
  }
  out.commit();
}

void ResultWriter::finish(const History& h, const Summary& s) {
  write_history(impl_->file.id(), h, s);
  impl_->file.close();
  impl_->out->commit();
  // The sidecar refers to the finished file by its name, so the pair can move together.
  XdmfDescription d;
  d.h5_file = fs::path(impl_->out->path()).filename().string();
  d.num_points = impl_->n;
  d.connectivity = "/points/index";
  d.static_attributes = {{"body", "/points/body", 1, XdmfNumber::i4},
                         {"volume", "/points/volume", 1, XdmfNumber::f8},
                         {"surface", "/points/surface", 1, XdmfNumber::u1}};
  for (std::size_t k = 0; k < frames_; ++k) {
    // Frames written at the same time (e.g. the last step twice) would break the
    // strictly increasing time axis ParaView needs: keep the first.
    if (!d.frames.empty() && !(impl_->times[k] > d.frames.back().time)) continue;
    const std::string g = "/frames/" + std::to_string(k);
    XdmfFrame fr;
    fr.time = impl_->times[k];
    fr.attributes = {{"u", g + "/u", 3}, {"v", g + "/v", 3}, {"damage", g + "/damage", 1}};
    if (impl_->has_contact_force[k]) fr.attributes.push_back({"contact_force", g + "/contact_force", 3});
    d.frames.push_back(fr);
  }
  if (d.frames.empty()) return;
  write_xdmf(xdmf_path_for(impl_->out->path()), d);
}

ResultData read_result(const std::string& path) {
  h5::File f = h5::File::open(path);
  ResultData d;
  d.model = detail::read_model_from(f);
  if (d.model.info.stage != Stage::result)
    throw geom::InputError(path + ": stage is '" + to_string(d.model.info.stage) +
                           "', expected a 'result' file — run pdsolve first");
  if (!h5::exists(f.id(), "/history"))
    throw geom::InputError(path + ": has no /history — the run did not finish; restart it from "
                           "its checkpoint with pdsolve --restart");
  for (const auto& name : h5::list(f, "/history")) {
    d.history.columns.push_back(name);
    d.history.values.push_back(h5::read_f8(f, "/history/" + name, {0}));
  }
  for (std::size_t c = 1; c < d.history.values.size(); ++c)
    if (d.history.values[c].size() != d.history.values[0].size())
      throw geom::InputError(path + ": /history/" + d.history.columns[c] +
                             " differs in length from /history/" + d.history.columns[0]);
  {
    h5::Id g = h5::open_group(f, "/history");
    H5O_info_t info;
    H5Oget_info(g.get(), &info);
    for (hsize_t i = 0; i < info.num_attrs; ++i) {
      ssize_t n = H5Aget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      std::string name(static_cast<std::size_t>(n), '\0');
      H5Aget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
      h5::Id a(H5Aopen(g.get(), name.c_str(), H5P_DEFAULT));
      h5::Id t(H5Aget_type(a.get()));
      if (H5Tget_class(t.get()) == H5T_STRING)
        d.summary.texts[name] = h5::attr_str(f, "/history", name);
      else
        d.summary.numbers[name] = h5::attr_f8(f, "/history", name);
    }
  }
  if (h5::exists(f.id(), "/frames")) {
    auto names = h5::list(f, "/frames");
    d.frame_steps.resize(names.size());
    d.frame_times.resize(names.size());
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string g = "/frames/" + std::to_string(k);
      if (!h5::exists(f.id(), g))
        throw geom::InputError(path + ": frames are not numbered 0.." +
                               std::to_string(names.size() - 1) + " (missing " + g + ")");
      d.frame_steps[k] = h5::attr_i8(f, g, "step");
      d.frame_times[k] = h5::attr_f8(f, g, "t");
    }
  }
  d.has_state = h5::exists(f.id(), "/state");
  return d;
}

Frame read_frame(const std::string& path, std::size_t k) {
  h5::File f = h5::File::open(path);
  const std::string g = "/frames/" + std::to_string(k);
  if (!h5::exists(f.id(), g))
    throw geom::InputError(path + ": has no frame " + std::to_string(k));
  Frame fr;
  std::vector<hsize_t> d;
  fr.damage = h5::read_f8(f, g + "/damage", {0}, &d);
  fr.u = h5::read_f8(f, g + "/u", {d[0], 3});
  fr.v = h5::read_f8(f, g + "/v", {d[0], 3});
  if (h5::exists(f.id(), g + "/contact_force"))
    fr.contact_force = h5::read_f8(f, g + "/contact_force", {d[0], 3});
  fr.t = h5::attr_f8(f, g, "t");
  fr.step = h5::attr_i8(f, g, "step");
  return fr;
}

CheckpointState read_state(const std::string& path) {
  h5::File f = h5::File::open(path);
  if (!h5::exists(f.id(), "/state"))
    throw geom::InputError(path + ": not a checkpoint (no /state)");
  CheckpointState s;
  auto read_all = [&](const std::string& sub, auto reader, auto& out) {
    const std::string g = "/state/" + sub;
    if (!h5::exists(f.id(), g)) return;
    for (const auto& name : h5::list(f, g)) out[name] = reader(f, g + "/" + name, {0}, nullptr);
  };
  read_all("f8", h5::read_f8, s.f8);
  read_all("u1", h5::read_u1, s.u1);
  read_all("u8", h5::read_u8, s.u8);
  return s;
}

}  // namespace pd
