// The planner's search engine: NLopt's global (and local) methods over a box, with evaluations journaled,
// run in parallel batches and resumable.
//
// NLopt asks for one point at a time and keeps its state to itself, so dmc drives it by *replay*: every
// round starts NLopt afresh with the same seed and answers each request from the journal (the points
// evaluated so far, in request order, checked bit for bit). When the journal runs out, the next requests
// are answered with a placeholder and collected, up to `batch` of them; NLopt is stopped, the collected
// points are evaluated in parallel and appended, and the next round replays. Population methods (ISRES,
// ESCH, CRS2's initial population) ask for a whole generation before they look at its values, so those
// requests are the ones the exact search makes; where a method does look (a speculative point came after a
// placeholder it used), the replay finds the point differs, drops it and the journal's tail, and asks
// again. The journal therefore only ever holds the exact search's sequence: the result is the same for any
// batch size, worker count or MPI size, and resuming a killed run (replaying its journal) continues the
// same search without losing its population.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace dmc::plan {

/// One NLopt run: "isres", "esch", "crs2" (global, need the box) or "bobyqa", "sbplx", "neldermead",
/// "cobyla" (local, from the previous stage's best point).
struct Stage {
  std::string algorithm = "isres";
  int evaluations = 100;
  int population = 0;  ///< 0: NLopt's default
};

bool knownAlgorithm(const std::string& name);
bool globalAlgorithm(const std::string& name);

struct SearchProblem {
  std::vector<double> lower, upper, x0;
  std::vector<Stage> stages;
  std::uint64_t seed = 1;
};

/// One evaluation: the point and what the evaluator returned for it (values[0] the fitness, minimized).
struct Record {
  std::vector<double> x, values;
};

/// The evaluations in request order, optionally kept in a text file (hexadecimal floats: bit-exact), one
/// line per record, flushed and synced after every batch. A last line cut short (the process was killed
/// while writing it) is dropped on opening; any other malformed line is an error naming the file and line.
class Journal {
 public:
  /// In memory only.
  Journal(std::size_t n, std::size_t m) : n_(n), m_(m) {}
  /// Backed by `path`: an existing journal is read (its n and m must match), else one is created.
  Journal(const std::string& path, std::size_t n, std::size_t m);

  std::size_t size() const { return records_.size(); }
  const std::vector<Record>& records() const { return records_; }
  void append(const std::vector<Record>& rs);
  /// Drops records k.. (the file is rewritten).
  void truncate(std::size_t k);
  const std::string& path() const { return path_; }

 private:
  void rewrite() const;
  std::string path_;
  std::size_t n_, m_;
  std::vector<Record> records_;
};

/// Evaluates points (in any order, in parallel); returns one values vector per point, same order.
using BatchEvaluator = std::function<std::vector<std::vector<double>>(const std::vector<std::vector<double>>&)>;

struct SearchResult {
  std::vector<double> x;  ///< the last stage's best point
  double f = 0.0;
  std::size_t evaluations = 0;  ///< in the journal (the exact search's)
  std::size_t discarded = 0;    ///< speculative evaluations that the search did not ask for
  std::size_t rounds = 0;       ///< evaluation batches run in this call
  std::vector<std::size_t> stageEnd;  ///< journal size at the end of each stage
  std::vector<int> nloptResult;       ///< per stage
};

/// Runs the search to its end, continuing `journal`. `progress` is called after every batch.
/// Throws std::runtime_error for a bad problem or an NLopt failure.
SearchResult runSearch(const SearchProblem& p, Journal& journal, const BatchEvaluator& evaluate, std::size_t batch,
                       const std::function<void(const Journal&)>& progress = {});

}  // namespace dmc::plan
