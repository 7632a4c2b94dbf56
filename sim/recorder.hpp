// The run folder: log.csv (one row per frame, 500 Hz), scenario.yaml (the resolved scenario), plan.csv
// (planned runs) and summary.json (the outcome and the motion metrics).
//
// log.csv's columns come from one table of (name, unit, getter): the header and every row are written
// from the same list, so they cannot drift apart. A column's header is name_unit ("true": the simulator's
// ground truth; "meas": what the whole-body layer saw).
#pragma once

#include "simulation.hpp"

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dmc::sim {

struct RunSummary;

/// What one frame's columns read: the Frame, and the truth that only the log needs (gathered once).
struct LogSample {
  const Frame* frame = nullptr;
  Vec3 zmp = Vec3::Zero();  ///< the true ZMP
  const std::vector<Vec6>* forceSensors = nullptr;  ///< true wrenches
  const std::vector<ImuTruth>* imus = nullptr;
  Vec3 disturbance = Vec3::Zero();
  std::vector<Vec3> pendulumX, pendulumV;
};

struct LogColumn {
  std::string name, unit;  ///< unit "" for a flag, a status or a quaternion component
  std::function<double(const LogSample&)> get;
  std::string header() const { return unit.empty() ? name : name + "_" + unit; }
};

/// log.csv's columns for this run (the online system's intermediates on runs under it).
std::vector<LogColumn> logColumns(const PreparedRun& run, const std::vector<Index>& jointBodies, bool online);

class Recorder : public FrameObserver {
 public:
  /// Opens `path` and writes the header (RuntimeError if it cannot be written). Reads the plant of `sim`
  /// (kept by the caller) at every frame.
  Recorder(Simulation& sim, const std::string& path);
  /// One row; RuntimeError (naming the file) when the write fails, e.g. on a full disk.
  void frame(const Frame& f) override;
  /// Writes what is buffered and closes the file; RuntimeError when that fails (the log would be cut
  /// short). A recorder destroyed without close() closes its file without checking (an unwinding run).
  void close();

 private:
  struct Closer {
    void operator()(std::FILE* f) const {
      if (f) std::fclose(f);
    }
  };
  const Model& m_;
  Plant& plant_;
  std::vector<LogColumn> columns_;
  std::vector<char> buffer_;  ///< stdio's buffer: a write call per 1 MiB, not per 4 KiB row (outlives file_)
  std::unique_ptr<std::FILE, Closer> file_;
  LogSample sample_;
  std::string path_;
  std::vector<char> row_;  ///< one formatted row
};

/// scenario.yaml and, on planned runs, plan.csv; creates the folder.
void writeRunInputs(const std::string& dir, const PreparedRun& run);
/// summary.json (through the one JSON writer, config::JsonWriter).
void writeSummaryJson(const std::string& path, const PreparedRun& run, const RunSummary& r);

}  // namespace dmc::sim
