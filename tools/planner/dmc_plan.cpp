// dmc-plan PLANNING_FILE [--out DIR] [--workers N] [--resume DIR] [--rank-check N]: motion generation by
// evolutionary search in the torque-controlled co-simulation (tools/planner/planning.hpp, search.hpp).
//
// Evaluations run on `--workers` threads (default: every core). Under mpirun every rank runs the same
// binary: rank 0 searches, every rank (rank 0 too) evaluates its share of each batch on its threads. The
// journal makes the result independent of how the batch is shared out.
#include "cli_number.hpp"
#include "planning.hpp"
#include "report.hpp"

#include "../../src/config/yaml_reader.hpp"

#include <dmc/errors.hpp>

// The C API only (Open MPI would otherwise pull in its deprecated C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numeric>
#include <random>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using dmc::plan::Planning;

namespace {

int usage(std::FILE* out) {
  std::fprintf(out,
               "usage: dmc-plan PLANNING_FILE [--set KEY=VALUE ...] [--out DIR] [--workers N] [--rank-check N] [--no-verify]\n"
               "       dmc-plan --resume DIR [--workers N]\n"
               "Searches the planning file's variables (NLopt: isres, esch, crs2, then optionally a local\n"
               "method) with every candidate run in the co-simulation, then runs the best with all of the\n"
               "motion's cycles. DIR (default results/plan/<planning file name>) gets journal.txt (every\n"
               "evaluation; --resume continues from it), convergence.csv, best.json, motion.yaml (the best\n"
               "motion as keyframes), plan.csv (its plan: dmc-cosim runs it with --set 'plan={file: DIR/plan.csv}')\n"
               "and verify/ (the full run). --workers: threads per process (default: all cores; under mpirun 1).\n"
               "--rank-check N: instead of searching, run N candidates (the start and N-1 random ones) both\n"
               "as the search evaluates them and in full, and report how alike they rank (rank_check.csv).\n"
               "--set KEY=VALUE: an edit of the planning file (YAML value), e.g. --set 'robust={conditions: 4,\n"
               "budget: ../scenarios/fragments/error_budget.yaml}'; recorded in DIR/planning_edits.txt, which\n"
               "--resume applies again.\n");
  return out == stdout ? 0 : 2;
}

bool underMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

// A missing or unreadable file is an error naming it, never read as empty.
std::string text(const std::string& path) { return dmc::config::readTextFile(path); }

/// Runs fn(i) for i in `items` on `workers` threads; the first exception is rethrown here.
template <class F>
void parallelFor(const std::vector<std::size_t>& items, unsigned workers, F&& fn) {
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::exception_ptr error;
  auto work = [&] {
    try {
      for (std::size_t k; (k = next++) < items.size();) fn(items[k]);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
      next = items.size();
    }
  };
  std::vector<std::thread> ts;
  const std::size_t extra = std::min<std::size_t>(workers, items.size());
  for (std::size_t t = 1; t < extra; ++t) ts.emplace_back(work);
  work();
  for (auto& t : ts) t.join();
  if (error) std::rethrow_exception(error);
}

/// FNV-1a of a file's bytes: resuming checks that the search's inputs are the ones it started with.
std::string fingerprint(const std::string& path) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : text(path)) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

/// Evaluates batches on the threads of every rank (one rank without MPI).
class Evaluator {
 public:
  Evaluator(const Planning& p, const dmc::plan::EvaluationInputs& in, unsigned workers, int rank, int size, bool mpi)
      : p_(p), in_(in), workers_(workers), rank_(rank), size_(size), mpi_(mpi) {}
  unsigned workers() const { return workers_; }
  int processes() const { return size_; }

  /// Rank 0: evaluate `xs` (`full`: all cycles).
  std::vector<std::vector<double>> operator()(const std::vector<std::vector<double>>& xs, bool full = false) const {
    if (xs.empty()) return {};  // an empty batch is the workers' stop signal
    int head[2] = {static_cast<int>(xs.size()), full ? 1 : 0};
    std::vector<double> flat;
    for (const auto& x : xs) flat.insert(flat.end(), x.begin(), x.end());
    if (mpi_) {
      MPI_Bcast(head, 2, MPI_INT, 0, MPI_COMM_WORLD);
      MPI_Bcast(flat.data(), static_cast<int>(flat.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    }
    const std::vector<double> all = share(head[0], head[1] != 0, flat);
    std::vector<std::vector<double>> r(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) r[i].assign(all.begin() + i * dmc::plan::kTerms, all.begin() + (i + 1) * dmc::plan::kTerms);
    return r;
  }

  /// Ranks > 0: evaluate what rank 0 sends until it sends an empty batch.
  void serve() const {
    for (;;) {
      int head[2];
      MPI_Bcast(head, 2, MPI_INT, 0, MPI_COMM_WORLD);
      if (head[0] == 0) return;
      std::vector<double> flat(static_cast<std::size_t>(head[0]) * p_.variables.size());
      MPI_Bcast(flat.data(), static_cast<int>(flat.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
      share(head[0], head[1] != 0, flat);
    }
  }

  void stop() const {
    if (!mpi_) return;
    int head[2] = {0, 0};
    MPI_Bcast(head, 2, MPI_INT, 0, MPI_COMM_WORLD);
  }

 private:
  // Point i is this rank's when i % size == rank; the others' values are zero here, and the sum over
  // ranks (exact: x + 0 == x) gathers them on rank 0.
  std::vector<double> share(int count, bool full, const std::vector<double>& flat) const {
    const std::size_t n = p_.variables.size(), m = dmc::plan::kTerms;
    std::vector<double> mine(static_cast<std::size_t>(count) * m, 0.0), sum(mine.size(), 0.0);
    std::vector<std::size_t> items;
    for (int i = rank_; i < count; i += size_) items.push_back(static_cast<std::size_t>(i));
    parallelFor(items, workers_, [&](std::size_t i) {
      const std::vector<double> x(flat.begin() + i * n, flat.begin() + (i + 1) * n);
      const std::vector<double> v = dmc::plan::evaluateCandidate(p_, in_, x, full);
      std::copy(v.begin(), v.end(), mine.begin() + i * m);
    });
    if (!mpi_) return mine;
    MPI_Reduce(mine.data(), sum.data(), static_cast<int>(mine.size()), MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    return sum;
  }

  const Planning& p_;
  const dmc::plan::EvaluationInputs& in_;
  unsigned workers_;
  int rank_, size_;
  bool mpi_;
};

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> idx(v.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) { return v[i] < v[j]; });
    std::vector<double> r(v.size());
    for (std::size_t k = 0; k < idx.size();) {  // ties share their mean rank
      std::size_t e = k;
      while (e + 1 < idx.size() && v[idx[e + 1]] == v[idx[k]]) ++e;
      for (std::size_t q = k; q <= e; ++q) r[idx[q]] = 0.5 * static_cast<double>(k + e);
      k = e + 1;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size()), mean = (n - 1) / 2;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : NAN;
}

/// Wall-clock seconds since the search started.
class Stopwatch {
 public:
  double operator()() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

struct Arguments {
  std::string planningPath, out, resume;
  std::vector<std::string> edits;  ///< --set: edits of the planning file
  long workers = -1, rankCheck = 0;
  bool verify = true, help = false;
};

Arguments parseArguments(int argc, char** argv) {
  Arguments r;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    auto count = [&](long lo) {
      try {
        return static_cast<long>(dmc::sim::cli::whole(value(), lo, 100000));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("bad value for " + a + ": " + e.what());
      }
    };
    if (a == "--help" || a == "-h") r.help = true;
    else if (a == "--out") r.out = value();
    else if (a == "--resume") r.resume = value();
    else if (a == "--workers") r.workers = count(1);
    else if (a == "--rank-check") r.rankCheck = count(2);
    else if (a == "--no-verify") r.verify = false;
    else if (a == "--set") r.edits.push_back(value());
    else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'");
    else if (r.planningPath.empty()) r.planningPath = a;
    else throw std::invalid_argument("more than one planning file");
    if (r.help) return r;
  }
  return r;
}

/// --resume DIR: the planning file and the folder come from DIR, and the planning file must be the one
/// the search started with.
void takeResumedSearch(Arguments& a) {
  if (a.resume.empty()) return;
  if (!a.planningPath.empty() || !a.out.empty() || !a.edits.empty())
    throw std::invalid_argument("--resume DIR takes the planning file, its edits and the folder from DIR");
  a.out = a.resume;
  if (fs::exists(a.out + "/planning_edits.txt")) {  // one edit per line (a folder from before --set has none)
    std::istringstream lines(text(a.out + "/planning_edits.txt"));
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) a.edits.push_back(line);
  }
  const std::string src = a.out + "/planning_source.txt";
  if (!fs::exists(src)) throw dmc::ConfigError(a.out + ": not a dmc-plan folder (no planning_source.txt)");
  a.planningPath = text(src);
  while (!a.planningPath.empty() && (a.planningPath.back() == '\n' || a.planningPath.back() == '\r')) a.planningPath.pop_back();
  if (!fs::exists(a.planningPath))
    throw dmc::ConfigError(a.planningPath + ": the planning file of the search in " + a.out + " no longer exists");
  if (text(a.planningPath) != text(a.out + "/planning.yaml"))
    throw dmc::ConfigError(a.planningPath + ": changed since the search in " + a.out + " started (its copy: " + a.out +
                             "/planning.yaml); remove " + a.out + " to search again");
}

/// A new search records its inputs in the folder; a resumed one must find the same scenario and motion
/// template (its journal answers for them).
void prepareSearchFolder(const Arguments& a, const Planning& p, const std::string& journalPath) {
  std::ostringstream inputs;
  for (const std::string& f : {p.scenario, p.motion}) inputs << fingerprint(f) << " " << f << "\n";
  if (a.resume.empty()) {
    if (fs::exists(journalPath))
      throw dmc::ConfigError(a.out + ": holds a search already (continue it with --resume " + a.out + ", or choose another --out)");
    fs::copy_file(a.planningPath, a.out + "/planning.yaml", fs::copy_options::overwrite_existing);
    std::ofstream(a.out + "/planning_source.txt") << fs::absolute(a.planningPath).lexically_normal().string() << "\n";
    std::ofstream edits(a.out + "/planning_edits.txt");
    for (const std::string& e : a.edits) {
      if (e.find('\n') != std::string::npos) throw std::invalid_argument("--set " + e + ": an edit must be one line");
      edits << e << "\n";
    }
    std::ofstream(a.out + "/inputs.txt") << inputs.str();
  } else if (text(a.out + "/inputs.txt") != inputs.str()) {
    throw dmc::ConfigError(a.out + "/inputs.txt: the scenario or motion template changed since the search started (was:\n" +
                             text(a.out + "/inputs.txt") + "now:\n" + inputs.str() + "); remove " + a.out + " to search again");
  }
}

/// --rank-check N: the start and N-1 uniform random candidates (seeded), evaluated short and full, and how
/// alike the two rank them.
void rankCheck(const Planning& p, const Evaluator& evaluate, long count, const std::string& out, const Stopwatch& wall) {
  const std::size_t n = p.variables.size();
  std::mt19937_64 rng(p.search.seed);
  std::vector<std::vector<double>> xs{p.search.x0};
  while (static_cast<long>(xs.size()) < count) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = std::uniform_real_distribution<double>(p.search.lower[i], p.search.upper[i])(rng);
    xs.push_back(x);
  }
  const auto shortV = evaluate(xs, false), fullV = evaluate(xs, true);
  evaluate.stop();
  std::ofstream csv(out + "/rank_check.csv");
  csv.precision(9);
  csv << "candidate,fitness_short,fitness_full,dy_short_m,dy_full_m,fall_short,fall_full\n";
  std::vector<double> a, b;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    csv << i << "," << shortV[i][0] << "," << fullV[i][0] << "," << shortV[i][dmc::plan::kDy] << "," << fullV[i][dmc::plan::kDy]
        << "," << shortV[i][dmc::plan::kFall] << "," << fullV[i][dmc::plan::kFall] << "\n";
    a.push_back(shortV[i][0]);
    b.push_back(fullV[i][0]);
  }
  const double rho = spearman(a, b);
  dmc::plan::writeRankCheckJson(out + "/rank_check.json", xs.size(), rho, wall());
  std::printf("rank check: %zu candidates, Spearman rank correlation short vs full %.3f (%s/rank_check.csv)\n", xs.size(), rho, out.c_str());
}

/// The search, journaled (a resumed one continues its journal), with its progress on stderr.
dmc::plan::SearchResult search(const Planning& p, const Evaluator& evaluate, dmc::plan::Journal& journal, const Stopwatch& wall) {
  std::size_t budget = 0;
  for (const auto& s : p.search.stages) budget += static_cast<std::size_t>(s.evaluations);
  const std::size_t batch = p.batch ? p.batch : static_cast<std::size_t>(evaluate.workers()) * static_cast<std::size_t>(evaluate.processes());
  const std::size_t resumed = journal.size();
  std::fprintf(stderr, "dmc-plan: %zu variables, %zu evaluations, %u worker thread(s) x %d process(es), batch %zu%s\n",
               p.variables.size(), budget, evaluate.workers(), evaluate.processes(), batch,
               resumed ? (", resuming after " + std::to_string(resumed)).c_str() : "");
  const bool tty = isatty(2) != 0;
  std::size_t lastShown = 0;
  auto progress = [&](const dmc::plan::Journal& j) {
    double best = HUGE_VAL;
    for (const auto& r : j.records()) best = std::min(best, r.values[0]);
    if (!tty && j.size() < lastShown + 20 && (j.size() < budget || j.size() == lastShown)) return;
    lastShown = j.size();
    std::fprintf(stderr, tty ? "\r  evaluations %5zu / %zu   best fitness %10.4f   %6.0f s" : "  evaluations %5zu / %zu   best fitness %10.4f   %6.0f s\n",
                 j.size(), budget, best, wall());
  };
  const dmc::plan::SearchResult res = dmc::plan::runSearch(
      p.search, journal, [&](const std::vector<std::vector<double>>& xs) { return evaluate(xs); }, batch, progress);
  if (tty) std::fprintf(stderr, "\n");
  return res;
}

void writeConvergence(const std::string& path, const Planning& p, const dmc::plan::Journal& journal, const dmc::plan::SearchResult& res) {
  std::ofstream csv(path);
  csv.precision(9);
  csv << "evaluation,stage,fitness,best_fitness\n";
  double best = HUGE_VAL;
  std::size_t stage = 0;
  for (std::size_t i = 0; i < journal.size(); ++i) {
    while (stage + 1 < res.stageEnd.size() && i >= res.stageEnd[stage]) ++stage;
    best = std::min(best, journal.records()[i].values[0]);
    csv << i + 1 << "," << p.search.stages[stage].algorithm << "," << journal.records()[i].values[0] << "," << best << "\n";
  }
}

void printResult(const dmc::plan::BestReport& r, const std::string& out) {
  const dmc::plan::SearchResult& res = *r.result;
  std::printf("dmc-plan: best fitness %.4f after %zu evaluations (%.0f s; %zu speculative discarded)\n", res.f, res.evaluations,
              r.searchWall, res.discarded);
  for (std::size_t i = 0; i < r.planning->variables.size(); ++i)
    std::printf("  %-14s %.6g\n", r.planning->variables[i].name.c_str(), res.x[i]);
  if (!r.verified) return;
  const std::vector<double>& full = r.verification;
  std::printf("  full motion: root dy %.4f m (planned %.4f), dx %.4f m, %s -> %s\n", full[dmc::plan::kDy], full[dmc::plan::kPlannedDy],
              full[dmc::plan::kDx],
              full[dmc::plan::kInvalid] ? ("INVALID: " + r.verificationFailure).c_str() : full[dmc::plan::kFall] ? "FELL" : "did not fall",
              out.c_str());
}

/// True (and says so on stderr) when no evaluation of the search was valid: a misnamed joint or contact, a
/// scenario that cannot run a plan. Its "best" is then the invalid weight at whatever point the search
/// ended on, not a result; the files stay for the diagnosis.
bool allInvalid(const dmc::plan::Journal& journal, const dmc::plan::BestReport& best) {
  for (const auto& r : journal.records())
    if (r.values[dmc::plan::kInvalid] == 0.0) return false;
  std::fprintf(stderr, "dmc-plan: error: none of the %zu evaluations was valid%s%s\n", journal.size(),
               best.verificationFailure.empty() ? "" : "; the best candidate's: ", best.verificationFailure.c_str());
  return true;
}

/// The search and its result files: journal.txt, convergence.csv, motion.yaml, verify/ and plan.csv (the
/// full run of the best candidate), best.json.
int searchAndReport(const Arguments& a, const Planning& p, const dmc::plan::EvaluationInputs& in, const Evaluator& evaluate,
                    const Stopwatch& wall) {
  const std::string journalPath = a.out + "/journal.txt";
  prepareSearchFolder(a, p, journalPath);
  dmc::plan::Journal journal(journalPath, p.variables.size(), dmc::plan::kTerms);
  dmc::plan::BestReport best;
  best.planningPath = a.planningPath;
  best.planning = &p;
  best.resumedAfter = journal.size();
  const dmc::plan::SearchResult res = search(p, evaluate, journal, wall);
  best.result = &res;
  best.searchWall = wall();
  best.workers = evaluate.workers();
  best.processes = evaluate.processes();
  for (const auto& r : journal.records())  // the search's own evaluation of the best candidate
    if (r.x == res.x) best.searchValues = r.values;
  if (best.searchValues.empty()) best.searchValues = evaluate({res.x})[0];
  writeConvergence(a.out + "/convergence.csv", p, journal, res);
  std::ofstream(a.out + "/motion.yaml") << dmc::plan::candidateMotionYaml(p, res.x);
  evaluate.stop();  // the verification runs here alone and writes its run folder
  if (a.verify) {
    best.verified = true;
    best.verification = dmc::plan::evaluateCandidate(p, in, res.x, true, a.out + "/verify", &best.verificationFailure);
    if (fs::exists(a.out + "/verify/plan.csv"))
      fs::copy_file(a.out + "/verify/plan.csv", a.out + "/plan.csv", fs::copy_options::overwrite_existing);
  }
  dmc::plan::writeBestJson(a.out + "/best.json", best);
  printResult(best, a.out);
  return allInvalid(journal, best) ? 1 : 0;
}

int run(int argc, char** argv, int rank, int size, bool mpi) {
  Arguments a = parseArguments(argc, argv);
  if (a.help) return rank == 0 ? usage(stdout) : 0;
  takeResumedSearch(a);
  if (a.planningPath.empty()) throw std::invalid_argument("no planning file");
  const Planning p = dmc::plan::loadPlanning(a.planningPath, a.edits);
  const dmc::plan::EvaluationInputs in = dmc::plan::loadEvaluationInputs(p);  // once per process
  const unsigned workers = a.workers > 0 ? static_cast<unsigned>(a.workers) : mpi ? 1u : std::max(1u, std::thread::hardware_concurrency());
  const Evaluator evaluate(p, in, workers, rank, size, mpi);
  if (rank != 0) {
    evaluate.serve();
    return 0;
  }
  if (a.out.empty()) a.out = "results/plan/" + fs::path(a.planningPath).stem().string();
  fs::create_directories(a.out);
  const Stopwatch wall;
  if (a.rankCheck > 0) {
    rankCheck(p, evaluate, a.rankCheck, a.out, wall);
    return 0;
  }
  return searchAndReport(a, p, in, evaluate, wall);
}

}  // namespace

int main(int argc, char** argv) {
  const bool mpi = underMpi();
  int rank = 0, size = 1;
  if (mpi) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  int rc = 0;
  try {
    rc = run(argc, argv, rank, size, mpi);
  } catch (const std::invalid_argument& e) {
    if (rank == 0) std::fprintf(stderr, "dmc-plan: %s\n", e.what());
    if (rank == 0) usage(stderr);
    rc = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dmc-plan: error: %s\n", e.what());
    rc = 1;
  }
  if (mpi) {
    if (rc != 0 && size > 1) MPI_Abort(MPI_COMM_WORLD, rc);  // the other ranks wait in a broadcast
    MPI_Finalize();
  }
  return rc;
}
