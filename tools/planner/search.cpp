#include "search.hpp"

#include <dmc/errors.hpp>

#include <nlopt.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <unistd.h>

namespace dmc::plan {
namespace {

struct Algorithm {
  const char* name;
  nlopt_algorithm id;
  bool global;
};
constexpr Algorithm kAlgorithms[] = {
    {"isres", NLOPT_GN_ISRES, true},       {"esch", NLOPT_GN_ESCH, true},
    {"crs2", NLOPT_GN_CRS2_LM, true},      {"bobyqa", NLOPT_LN_BOBYQA, false},
    {"sbplx", NLOPT_LN_SBPLX, false},      {"neldermead", NLOPT_LN_NELDERMEAD, false},
    {"cobyla", NLOPT_LN_COBYLA, false},
};

const Algorithm* findAlgorithm(const std::string& name) {
  for (const auto& a : kAlgorithms)
    if (name == a.name) return &a;
  return nullptr;
}

std::string header(std::size_t n, std::size_t m) {
  return "dmc-plan journal 1 n=" + std::to_string(n) + " m=" + std::to_string(m);
}

void writeRecord(std::FILE* f, const Record& r) {
  for (std::size_t i = 0; i < r.x.size(); ++i) std::fprintf(f, i ? " %a" : "%a", r.x[i]);
  std::fprintf(f, " ;");
  for (double v : r.values) std::fprintf(f, " %a", v);
  std::fprintf(f, "\n");
}

void syncClose(std::FILE* f, const std::string& path) {
  const bool ok = std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  if (std::fclose(f) != 0 || !ok) throw dmc::RuntimeError(path + ": cannot be written");
}

bool sameBits(const std::vector<double>& a, const double* b, std::size_t n) {
  return a.size() == n && std::memcmp(a.data(), b, n * sizeof(double)) == 0;
}

/// The replay's state, shared with NLopt's objective callback.
struct Replay {
  const Journal* journal = nullptr;
  std::size_t cursor = 0;  ///< next journal record to answer from
  /// Set when a journal record differs from the request: the journal is cut there after this round.
  std::size_t cutAt = static_cast<std::size_t>(-1);
  std::vector<std::vector<double>> pending;
  std::size_t batch = 1;
  nlopt_opt opt = nullptr;
  std::exception_ptr error;  ///< nothing may be thrown through NLopt's C frames
};

// A request the journal cannot answer is collected; its placeholder value (a poor fitness) only steers
// requests that are then checked against the real values and dropped if they differ.
constexpr double kPlaceholder = 1e30;

double objective(unsigned n, const double* x, double* /*grad*/, void* data) noexcept {
  Replay& r = *static_cast<Replay*>(data);
  try {
    if (r.pending.empty() && r.cutAt == static_cast<std::size_t>(-1) && r.cursor < r.journal->size()) {
      const Record& rec = r.journal->records()[r.cursor];
      if (sameBits(rec.x, x, n)) {
        ++r.cursor;
        return rec.values[0];
      }
      r.cutAt = r.cursor;  // a speculative point the exact search does not ask for: it and what follows go
    }
    r.pending.emplace_back(x, x + n);
    if (r.pending.size() >= r.batch) nlopt_force_stop(r.opt);
  } catch (...) {
    r.error = std::current_exception();
    nlopt_force_stop(r.opt);
  }
  return kPlaceholder;
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

}  // namespace

bool knownAlgorithm(const std::string& name) { return findAlgorithm(name) != nullptr; }
bool globalAlgorithm(const std::string& name) {
  const Algorithm* a = findAlgorithm(name);
  return a && a->global;
}

Journal::Journal(const std::string& path, std::size_t n, std::size_t m) : path_(path), n_(n), m_(m) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    rewrite();
    return;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw dmc::RuntimeError(path + ": exists but cannot be read");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0, lineNo = 0;
  bool cut = false;
  while (pos < all.size()) {
    const std::size_t eol = all.find('\n', pos);
    ++lineNo;
    if (eol == std::string::npos) {  // killed mid-line: the record was never complete
      cut = true;
      break;
    }
    const std::string line = all.substr(pos, eol - pos);
    pos = eol + 1;
    const std::string where = path + ":" + std::to_string(lineNo) + ": ";
    if (lineNo == 1) {
      if (line != header(n, m))
        throw dmc::ConfigError(where + "not a journal of this planning problem (expected '" + header(n, m) + "', found '" + line + "')");
      continue;
    }
    Record r;
    std::istringstream ls(line);
    bool values = false;
    for (std::string tok; ls >> tok;) {
      if (tok == ";") {
        if (values) throw dmc::ConfigError(where + "two ';' in a record");
        values = true;
        continue;
      }
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(tok.c_str(), &end);
      if (*end != '\0' || errno == ERANGE) throw dmc::ConfigError(where + "'" + tok + "' is not a number");
      (values ? r.values : r.x).push_back(v);
    }
    if (!values || r.x.size() != n || r.values.size() != m)
      throw dmc::ConfigError(where + "a record needs " + std::to_string(n) + " coordinates, ';' and " + std::to_string(m) + " values");
    records_.push_back(std::move(r));
  }
  if (lineNo == 0 || (lineNo == 1 && cut)) throw dmc::ConfigError(path + ": empty or cut before its header");
  if (cut) rewrite();
}

void Journal::append(const std::vector<Record>& rs) {
  for (const Record& r : rs)
    if (r.x.size() != n_ || r.values.size() != m_) throw std::logic_error("journal record of the wrong size");
  records_.insert(records_.end(), rs.begin(), rs.end());
  if (path_.empty()) return;
  std::FILE* f = std::fopen(path_.c_str(), "a");
  if (!f) throw dmc::RuntimeError(path_ + ": cannot be written");
  for (const Record& r : rs) writeRecord(f, r);
  syncClose(f, path_);
}

void Journal::truncate(std::size_t k) {
  if (k >= records_.size()) return;
  records_.resize(k);
  rewrite();
}

void Journal::rewrite() const {
  if (path_.empty()) return;
  // Written aside and renamed: a kill during the rewrite leaves the old journal or the new one.
  const std::string tmp = path_ + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw dmc::RuntimeError(tmp + ": cannot be written");
  std::fprintf(f, "%s\n", header(n_, m_).c_str());
  for (const Record& r : records_) writeRecord(f, r);
  syncClose(f, tmp);
  if (std::rename(tmp.c_str(), path_.c_str()) != 0) throw dmc::RuntimeError(path_ + ": cannot be replaced");
}

namespace {

void checkProblem(const SearchProblem& p) {
  const std::size_t n = p.x0.size();
  if (n == 0 || p.lower.size() != n || p.upper.size() != n) throw dmc::ConfigError("search: bounds and start point differ in size");
  for (std::size_t i = 0; i < n; ++i)
    if (!(p.lower[i] < p.upper[i]) || !(p.x0[i] >= p.lower[i] && p.x0[i] <= p.upper[i]))
      throw dmc::ConfigError("search: variable " + std::to_string(i) + ": needs lower < upper and the start inside");
  if (p.stages.empty()) throw dmc::ConfigError("search: no stages");
  for (const Stage& s : p.stages) {
    if (!findAlgorithm(s.algorithm)) throw dmc::ConfigError("search: unknown algorithm '" + s.algorithm + "'");
    if (s.evaluations < 1) throw dmc::ConfigError("search: a stage needs at least one evaluation");
  }
}

/// One NLopt run of stage `s` from x, answered by the replay; x and f are its result.
nlopt_result runStage(const SearchProblem& p, const Stage& s, Replay& r, std::vector<double>& x, double& f) {
  const Algorithm* a = findAlgorithm(s.algorithm);
  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter> opt(nlopt_create(a->id, static_cast<unsigned>(x.size())));
  if (!opt) throw dmc::RuntimeError("search: NLopt cannot create " + s.algorithm);
  r.opt = opt.get();
  nlopt_set_lower_bounds(r.opt, p.lower.data());
  nlopt_set_upper_bounds(r.opt, p.upper.data());
  nlopt_set_maxeval(r.opt, s.evaluations);
  if (s.population > 0) nlopt_set_population(r.opt, static_cast<unsigned>(s.population));
  nlopt_set_min_objective(r.opt, objective, &r);
  const nlopt_result code = nlopt_optimize(r.opt, x.data(), &f);
  r.opt = nullptr;
  if (r.error) std::rethrow_exception(r.error);
  return code;
}

/// Replays every stage from the start; false when it stopped for points the journal does not hold
/// (r.pending). res gets each completed stage's end and NLopt result.
bool replayStages(const SearchProblem& p, const Journal& journal, Replay& r, SearchResult& res, std::vector<double>& x,
                  double& f) {
  res.stageEnd.clear();
  res.nloptResult.clear();
  std::size_t stageStart = 0;
  for (const Stage& s : p.stages) {
    const nlopt_result code = runStage(p, s, r, x, f);
    if (!r.pending.empty()) return false;  // stopped to evaluate; the stage's x and f are not real
    // NLopt's failures after evaluations (a local method's round-off limit, a degenerate simplex) end
    // the stage, not the search: its result is the stage's best evaluated point.
    if (code < 0) {
      if (r.cursor == stageStart)
        throw dmc::RuntimeError("search: " + s.algorithm + " failed before evaluating (NLopt code " + std::to_string(code) + ")");
      f = HUGE_VAL;
      for (std::size_t k = stageStart; k < r.cursor; ++k)
        if (journal.records()[k].values[0] < f) {
          f = journal.records()[k].values[0];
          x = journal.records()[k].x;
        }
    }
    res.stageEnd.push_back(r.cursor);
    res.nloptResult.push_back(code);
    stageStart = r.cursor;
  }
  return true;
}

/// The records of the pending points. A point evaluated before (a local stage starts at the best one) is
/// answered from the journal or its first occurrence in the batch: evaluations are deterministic.
std::vector<Record> evaluatePending(const Journal& journal, const std::vector<std::vector<double>>& pending,
                                    const BatchEvaluator& evaluate) {
  std::vector<Record> add(pending.size());
  std::vector<std::vector<double>> fresh;
  std::vector<long> from(add.size(), -1);  // index into fresh
  for (std::size_t i = 0; i < add.size(); ++i) {
    add[i].x = pending[i];
    const std::size_t n = add[i].x.size();
    for (const Record& old : journal.records())
      if (sameBits(old.x, add[i].x.data(), n)) add[i].values = old.values;
    for (std::size_t k = 0; k < i && add[i].values.empty() && from[i] < 0; ++k)
      if (sameBits(add[k].x, add[i].x.data(), n)) { add[i].values = add[k].values; from[i] = from[k]; }
    if (add[i].values.empty() && from[i] < 0) {
      from[i] = static_cast<long>(fresh.size());
      fresh.push_back(add[i].x);
    }
  }
  const std::vector<std::vector<double>> values = fresh.empty() ? std::vector<std::vector<double>>{} : evaluate(fresh);
  if (values.size() != fresh.size()) throw std::logic_error("search: the evaluator returned the wrong number of results");
  for (std::size_t i = 0; i < add.size(); ++i) {
    if (from[i] >= 0) add[i].values = values[static_cast<std::size_t>(from[i])];
    if (add[i].values.empty() || std::isnan(add[i].values[0])) throw std::logic_error("search: the evaluator returned no fitness");
  }
  return add;
}

}  // namespace

SearchResult runSearch(const SearchProblem& p, Journal& journal, const BatchEvaluator& evaluate, std::size_t batch,
                       const std::function<void(const Journal&)>& progress) {
  checkProblem(p);
  if (batch < 1) batch = 1;
  SearchResult res;
  for (;;) {
    nlopt_srand(static_cast<unsigned long>(p.seed));  // the same random stream in every replay
    Replay r;
    r.journal = &journal;
    r.batch = batch;
    std::vector<double> x = p.x0;
    double f = HUGE_VAL;
    const bool complete = replayStages(p, journal, r, res, x, f);
    if (r.cutAt != static_cast<std::size_t>(-1)) {
      res.discarded += journal.size() - r.cutAt;
      journal.truncate(r.cutAt);
    }
    if (complete) {
      // Records beyond what the search asked for (a journal of a longer search): not part of this one.
      res.discarded += journal.size() - r.cursor;
      journal.truncate(r.cursor);
      res.x = x;
      res.f = f;
      res.evaluations = journal.size();
      return res;
    }
    journal.append(evaluatePending(journal, r.pending, evaluate));
    ++res.rounds;
    if (progress) progress(journal);
  }
}

}  // namespace dmc::plan
