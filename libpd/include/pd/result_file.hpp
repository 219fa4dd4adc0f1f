#pragma once
/// @file result_file.hpp
/// The result stage of the schema (DESIGN.md §2): /history, /frames/<k>, summary attributes,
/// and the checkpoint state that lets `pdsolve --restart` continue a run bit for bit.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pd/model.hpp"

namespace pd {

/// /history: one row per output, one column per quantity (all f8).
struct History {
  std::vector<std::string> columns;           ///< e.g. t, strain, stress, ...
  std::vector<std::vector<double>> values;    ///< #columns × #rows

  /// Index of a column, adding it if new.
  std::size_t column(const std::string& name);
  /// Column by name; throws geom::InputError naming the column when absent.
  const std::vector<double>& at(const std::string& name) const;
  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  /// Appends one row given as (name, value) pairs, in the order of the columns.
  void append(const std::vector<std::pair<std::string, double>>& row);
};

/// One output frame /frames/<k>: fields on the points, in the order of /points.
struct Frame {
  std::int64_t step = 0;
  double t = 0;                       ///< [s]
  std::vector<double> u;              ///< #N×3 displacement [m]
  std::vector<double> v;              ///< #N×3 velocity [m/s]
  std::vector<double> damage;         ///< #N φ ∈ [0,1]
  std::vector<double> contact_force;  ///< #N×3 contact force [N] (empty: not written)
};

/// Summary attributes on /history (points, bonds, steps, loop wall time, …).
struct Summary {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
};

/// Full solver state in a checkpoint: named arrays and scalars, whatever the solver needs to
/// continue exactly (u, v, bond flags, step, time, RNG state, …).
struct CheckpointState {
  std::map<std::string, std::vector<double>> f8;
  std::map<std::string, std::vector<std::uint8_t>> u1;
  std::map<std::string, std::vector<std::uint64_t>> u8;
};

/// Writes a result file while a run goes on: the sample model first, frames as they come,
/// history and summary at the end. Everything goes to "<path>.tmp", renamed by finish().
class ResultWriter {
 public:
  /// Starts a new result: writes `sample` (its stage becomes `result`, creator replaced).
  ResultWriter(const std::string& path, const Model& sample, const std::string& creator);
  /// Continues a run from a checkpoint file: its frames are kept, its state and history are
  /// returned through read_checkpoint() by the caller (and left out of the new file, with the
  /// space they held).
  static std::unique_ptr<ResultWriter> resume(const std::string& path,
                                              const std::string& checkpoint,
                                              const std::string& creator);
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  /// Number of frames written so far (including those from a resumed checkpoint).
  std::size_t frames() const { return frames_; }
  /// Writes /frames/<frames()> and flushes.
  void write_frame(const Frame& f);
  /// Writes `f` in time order among the frames written so far (the later ones renumbered one
  /// up), e.g. the frame at the peak once the run knows it was the peak; does nothing where a
  /// frame of the same time exists.
  void insert_frame(const Frame& f);
  /// Deletes the frames at `positions` (ascending, each < frames()), numbers the others
  /// 0, 1, … in their order, and rewrites the file without the space the dropped ones held
  /// (h5::copy_live): pdsolve's adaptive frames (FrameSchedule) thin themselves so.
  /// @throws geom::InputError for positions out of order or range, or an I/O failure
  void drop_frames(const std::vector<std::size_t>& positions);
  /// Writes a checkpoint: a copy of the result so far plus /history, summary and /state,
  /// atomically replacing `checkpoint`.
  void write_checkpoint(const std::string& checkpoint, const History& h, const Summary& s,
                        const CheckpointState& state);
  /// Writes /history and the summary, closes and renames the file into place, then writes
  /// the XDMF sidecar (xdmf_path_for(path)) that ParaView opens.
  void finish(const History& h, const Summary& s);

 private:
  ResultWriter() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t frames_ = 0;
};

/// The XDMF sidecar of a result file: "dir/result.h5" → "dir/result.xmf".
std::string xdmf_path_for(const std::string& h5_path);

/// What a result or checkpoint file holds, frames excepted (read them with read_frame).
struct ResultData {
  Model model;                     ///< the sample, stage `result`
  History history;
  Summary summary;
  std::vector<std::int64_t> frame_steps;  ///< step of each frame k
  std::vector<double> frame_times;        ///< t of each frame k [s]
  bool has_state = false;                 ///< a checkpoint
};

/// Reads a result (or checkpoint) file without its frames.
/// @throws geom::InputError for a file of another stage, or one missing /history
ResultData read_result(const std::string& path);
/// Reads frame k of a result file.
Frame read_frame(const std::string& path, std::size_t k);
/// Reads the solver state of a checkpoint file.
/// @throws geom::InputError if the file holds no /state ("not a checkpoint")
CheckpointState read_state(const std::string& path);

}  // namespace pd
