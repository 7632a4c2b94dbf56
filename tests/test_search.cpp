// The planner's search engine (tools/planner/search.hpp) on analytic objectives: the replayed, batched
// search is the exact NLopt search (against NLopt called directly) for any batch size and evaluation order, resumes from a journal cut
// anywhere (even mid-line) to the same result, finds known minima, and rejects broken journals.
#include "search.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace {

using dmc::plan::Journal;
using dmc::plan::Record;
using dmc::plan::SearchProblem;
using dmc::plan::Stage;

// Shifted Rosenbrock-like valley plus a second value (a "term") so records carry several values.
std::vector<double> objective(const std::vector<double>& x) {
  double f = 0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    f += 100 * std::pow(x[i + 1] - 0.5 - (x[i] - 0.5) * (x[i] - 0.5), 2) + std::pow(1.5 - x[i], 2);
  return {f, x[0] * x[0]};
}

// Evaluates a batch on threads, last point first: the engine must not depend on the order of completion.
std::vector<std::vector<double>> threadedEvaluate(const std::vector<std::vector<double>>& xs, long* calls = nullptr) {
  std::vector<std::vector<double>> r(xs.size());
  std::vector<std::thread> ts;
  for (std::size_t i = xs.size(); i-- > 0;) ts.emplace_back([&, i] { r[i] = objective(xs[i]); });
  for (auto& t : ts) t.join();
  if (calls) *calls += static_cast<long>(xs.size());
  return r;
}

SearchProblem problem(const std::string& algorithm, int evals, int population = 0) {
  SearchProblem p;
  p.lower = {-2, -2, -2};
  p.upper = {3, 3, 3};
  p.x0 = {0, 0, 0};
  p.stages = {Stage{algorithm, evals, population}};
  p.seed = 7;
  return p;
}

/// The independent reference: the stages run by NLopt itself, one after the other from x0, every
/// evaluation in the order NLopt asks for it (repeats included). A stage that fails after evaluating ends
/// with its best point, as SearchProblem documents. Returns the evaluated points; x, f and each stage's
/// NLopt result get the search's.
std::vector<std::vector<double>> directNlopt(const SearchProblem& p, std::vector<double>& x, double& fBest,
                                             std::vector<int>& codes) {
  struct Log {
    std::vector<std::vector<double>> points;
    std::vector<double> f;
  } log;
  auto f = [](unsigned n, const double* xs, double*, void* data) {
    auto* l = static_cast<Log*>(data);
    l->points.emplace_back(xs, xs + n);
    l->f.push_back(objective(l->points.back())[0]);
    return l->f.back();
  };
  const std::pair<const char*, nlopt_algorithm> ids[] = {
      {"isres", NLOPT_GN_ISRES}, {"esch", NLOPT_GN_ESCH}, {"crs2", NLOPT_GN_CRS2_LM},
      {"sbplx", NLOPT_LN_SBPLX}, {"neldermead", NLOPT_LN_NELDERMEAD}};
  nlopt_srand(static_cast<unsigned long>(p.seed));
  x = p.x0;
  for (const Stage& s : p.stages) {
    nlopt_algorithm id = NLOPT_NUM_ALGORITHMS;
    for (const auto& [name, a] : ids)
      if (s.algorithm == name) id = a;
    if (id == NLOPT_NUM_ALGORITHMS) {
      ADD_FAILURE() << "the reference does not know " << s.algorithm;
      return {};
    }
    nlopt_opt o = nlopt_create(id, static_cast<unsigned>(x.size()));
    nlopt_set_lower_bounds(o, p.lower.data());
    nlopt_set_upper_bounds(o, p.upper.data());
    nlopt_set_maxeval(o, s.evaluations);
    if (s.population > 0) nlopt_set_population(o, static_cast<unsigned>(s.population));
    nlopt_set_min_objective(o, f, &log);
    const std::size_t start = log.points.size();
    const nlopt_result code = nlopt_optimize(o, x.data(), &fBest);
    nlopt_destroy(o);
    codes.push_back(code);
    if (code < 0 && log.points.size() == start) {
      ADD_FAILURE() << s.algorithm << " failed before evaluating";
      return {};
    }
    if (code < 0) {  // the stage's first minimal point (strict <, as the search takes it)
      fBest = HUGE_VAL;
      for (std::size_t k = start; k < log.points.size(); ++k)
        if (log.f[k] < fBest) {
          fBest = log.f[k];
          x = log.points[k];
        }
    }
  }
  return log.points;
}

std::size_t distinct(const Journal& j) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < j.size(); ++i) {
    bool seen = false;
    for (std::size_t k = 0; k < i && !seen; ++k) seen = j.records()[k].x == j.records()[i].x;
    n += seen ? 0 : 1;
  }
  return n;
}


std::string scratch(const std::string& name) {
  static const std::string dir = dmc::test::scratchDir("search");
  const std::string p = dir + "/" + name;
  std::filesystem::remove(p);
  return p;
}

TEST(Search, SameSearchForEveryBatchSize) {
  for (const char* alg : {"isres", "esch", "crs2"}) {
    SearchProblem p = problem(alg, 120, 10);
    p.stages.push_back(Stage{"sbplx", 30, 0});
    std::vector<double> direct;
    double fDirect = 0;
    std::vector<int> codes;
    const std::vector<std::vector<double>> nloptPoints = directNlopt(p, direct, fDirect, codes);
    ASSERT_EQ(nloptPoints.size(), 150u) << alg;
    std::vector<Record> reference;
    std::vector<double> bestRef;
    for (std::size_t batch : {1, 2, 5, 13}) {
      Journal j(3, 2);
      long calls = 0;
      const auto r = dmc::plan::runSearch(p, j, [&](const auto& xs) { return threadedEvaluate(xs, &calls); }, batch);
      ASSERT_EQ(j.size(), 150u) << alg;
      // Every evaluation is a distinct point of the journal or a discarded speculation.
      EXPECT_GE(static_cast<std::size_t>(calls), distinct(j)) << alg;
      EXPECT_LE(static_cast<std::size_t>(calls), distinct(j) + r.discarded) << alg;
      if (reference.empty()) {
        // Batch 1 against NLopt itself: the same points in the same order, the same result.
        for (std::size_t i = 0; i < j.size(); ++i) ASSERT_EQ(j.records()[i].x, nloptPoints[i]) << alg << " record " << i;
        EXPECT_EQ(r.x, direct) << alg;
        EXPECT_EQ(r.f, fDirect) << alg;
        EXPECT_EQ(r.nloptResult, codes) << alg;
        reference = j.records();
        bestRef = r.x;
        EXPECT_EQ(r.discarded, 0u) << alg << ": batch 1 never speculates";
        continue;
      }
      for (std::size_t i = 0; i < j.size(); ++i) {
        ASSERT_EQ(j.records()[i].x, reference[i].x) << alg << " batch " << batch << " record " << i;
        ASSERT_EQ(j.records()[i].values, reference[i].values);
      }
      EXPECT_EQ(r.x, bestRef) << alg << " batch " << batch;
    }
  }
}

TEST(Search, PopulationMethodsBatchWithoutWaste) {
  // ISRES with a population of 10 and batches of 5: every speculative request is one the exact search
  // makes, so the batches are full and nothing is thrown away.
  Journal j(3, 2);
  long calls = 0;
  const auto r = dmc::plan::runSearch(problem("isres", 100, 10), j, [&](const auto& xs) { return threadedEvaluate(xs, &calls); }, 5);
  EXPECT_EQ(calls, 100);
  EXPECT_EQ(r.discarded, 0u);
  EXPECT_EQ(r.rounds, 20u);
}

TEST(Search, RepeatedPointsAreNotReevaluated) {
  // A local stage starts by evaluating the global stage's best point again: answered from the journal.
  SearchProblem p = problem("isres", 60, 10);
  p.stages.push_back(Stage{"sbplx", 20, 0});
  Journal j(3, 2);
  long calls = 0;
  const auto r = dmc::plan::runSearch(p, j, [&](const auto& xs) { return threadedEvaluate(xs, &calls); }, 1);
  EXPECT_EQ(j.size(), 80u);
  EXPECT_EQ(r.discarded, 0u);
  EXPECT_LT(distinct(j), j.size()) << "the local stage repeats the global stage's best point";
  EXPECT_EQ(static_cast<std::size_t>(calls), distinct(j));
}

TEST(Search, FindsTheMinimum) {
  // A shifted bowl, minimum f = 0 at c: ISRES gets near it, the local stage polishes.
  const std::vector<double> c{1.2, -0.7, 2.1};
  auto bowl = [&](const std::vector<std::vector<double>>& xs) {
    std::vector<std::vector<double>> r;
    for (const auto& x : xs) {
      double f = 0;
      for (std::size_t i = 0; i < 3; ++i) f += (x[i] - c[i]) * (x[i] - c[i]) * (1.0 + i);
      r.push_back({f, 0.0});
    }
    return r;
  };
  SearchProblem p = problem("isres", 1500, 30);
  Journal j(3, 2);
  const auto g = dmc::plan::runSearch(p, j, bowl, 6);
  EXPECT_LT(g.f, 1e-2) << "ISRES alone";
  p.stages.push_back(Stage{"sbplx", 300, 0});
  Journal j2(3, 2);
  const auto r = dmc::plan::runSearch(p, j2, bowl, 6);
  EXPECT_LT(r.f, 1e-8);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], c[i], 1e-4);
  EXPECT_EQ(r.f, bowl({r.x})[0][0]);
  // The result is the journal's best record.
  double best = HUGE_VAL;
  for (const auto& rec : j2.records()) best = std::min(best, rec.values[0]);
  EXPECT_EQ(r.f, best);
}

TEST(Search, ResumesFromAJournalCutAnywhere) {
  SearchProblem p = problem("isres", 90, 10);
  p.stages.push_back(Stage{"neldermead", 20, 0});
  const std::string full = scratch("full.txt");
  std::vector<double> bestFull;
  {
    Journal j(full, 3, 2);
    bestFull = dmc::plan::runSearch(p, j, [](const auto& xs) { return threadedEvaluate(xs); }, 3).x;
  }
  const std::string text = dmc::test::readAll(full);
  // Cut after k whole lines, and in the middle of the next one (a kill while it was written).
  for (std::size_t cutLines : {1, 2, 17, 60, 95}) {
    std::size_t pos = 0;
    for (std::size_t l = 0; l < cutLines; ++l) pos = text.find('\n', pos) + 1;
    const std::string part = scratch("part.txt");
    std::ofstream(part, std::ios::binary) << text.substr(0, pos + 11);
    Journal j(part, 3, 2);
    EXPECT_EQ(j.size(), cutLines - 1) << "the cut line is dropped";
    long calls = 0;
    const auto r = dmc::plan::runSearch(p, j, [&](const auto& xs) { return threadedEvaluate(xs, &calls); }, 4);
    EXPECT_EQ(r.x, bestFull) << "cut after " << cutLines;
    EXPECT_EQ(dmc::test::readAll(part), text) << "the resumed journal is the uninterrupted one";
    EXPECT_LE(static_cast<std::size_t>(calls), 110 - (cutLines - 1) + r.discarded) << "the journal's evaluations are not redone";
  }
}

TEST(Search, ResumesFromAKilledRunsJournal) {
  // Snapshots of the journal after every batch of a speculating search (ESCH, then Nelder-Mead whose
  // speculation mostly fails): what a kill leaves, speculative tail included. Each resumes, with another
  // batch size and with its last line torn, to the uninterrupted journal and result.
  SearchProblem p = problem("esch", 60, 8);
  p.stages.push_back(Stage{"neldermead", 25, 0});
  const std::string full = scratch("killed_full.txt");
  std::vector<std::string> snapshots;
  std::vector<double> bestFull;
  {
    Journal j(full, 3, 2);
    bestFull = dmc::plan::runSearch(p, j, [](const auto& xs) { return threadedEvaluate(xs); }, 3,
                                    [&](const Journal&) { snapshots.push_back(dmc::test::readAll(full)); }).x;
  }
  const std::string text = dmc::test::readAll(full);
  ASSERT_GT(snapshots.size(), 20u);
  std::size_t speculativeTails = 0;
  for (std::size_t k = 0; k < snapshots.size(); k += 3) {
    speculativeTails += text.compare(0, snapshots[k].size(), snapshots[k]) != 0;
    for (bool torn : {false, true}) {
      const std::string part = scratch("killed_part.txt");
      std::string cut = snapshots[k];
      if (torn) cut.resize(cut.size() - 7);
      std::ofstream(part, std::ios::binary) << cut;
      Journal j(part, 3, 2);
      const auto r = dmc::plan::runSearch(p, j, [](const auto& xs) { return threadedEvaluate(xs); }, 2);
      EXPECT_EQ(r.x, bestFull) << "snapshot " << k << (torn ? " torn" : "");
      EXPECT_EQ(dmc::test::readAll(part), text) << "snapshot " << k << (torn ? " torn" : "");
    }
  }
  EXPECT_GT(speculativeTails, 0u) << "no snapshot held a discarded speculation: the test proves less than it says";
}

TEST(Search, AFinishedJournalIsNotEvaluatedAgain) {
  const SearchProblem p = problem("crs2", 50);
  const std::string path = scratch("done.txt");
  std::vector<double> first;
  {
    Journal j(path, 3, 2);
    first = dmc::plan::runSearch(p, j, [](const auto& xs) { return threadedEvaluate(xs); }, 2).x;
  }
  Journal j(path, 3, 2);
  long calls = 0;
  const auto r = dmc::plan::runSearch(p, j, [&](const auto& xs) { return threadedEvaluate(xs, &calls); }, 2);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(r.x, first);
}

TEST(Search, BrokenJournalsAreErrorsNamingTheLine) {
  const std::string path = scratch("bad.txt");
  auto expectError = [&](const std::string& content, const std::string& what) {
    std::ofstream(path, std::ios::binary) << content;
    try {
      Journal j(path, 3, 2);
      ADD_FAILURE() << "accepted: " << content;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string header = "dmc-plan journal 1 n=3 m=2\n";
  expectError("dmc-plan journal 1 n=4 m=2\n", "bad.txt:1: not a journal of this planning problem");
  expectError(header + "0x1p+0 0x1p+0 0x1p+0 ; 0x1p+0 0x0p+0\n0x1p+0 zz 0x1p+0 ; 0x1p+0 0x0p+0\n", "bad.txt:3: 'zz' is not a number");
  expectError(header + "0x1p+0 0x1p+0 ; 0x1p+0 0x0p+0\n", "bad.txt:2: a record needs 3 coordinates");
  expectError(header + "0x1p+0 0x1p+0 0x1p+0 0x1p+0 0x0p+0\n", "bad.txt:2: a record needs");
  expectError(header + "0x1p+0 0x1p+0 0x1p+0 ; 0x1p+0 ; 0x0p+0\n", "bad.txt:2: two ';'");
  expectError("dmc-plan jour", "empty or cut before its header");
}

TEST(Search, BadProblemsAreErrors) {
  Journal j(3, 2);
  auto eval = [](const auto& xs) { return threadedEvaluate(xs); };
  SearchProblem p = problem("isres", 10);
  p.x0 = {5, 0, 0};
  EXPECT_THROW(dmc::plan::runSearch(p, j, eval, 1), std::runtime_error);
  p = problem("simplex-annealing", 10);
  EXPECT_THROW(dmc::plan::runSearch(p, j, eval, 1), std::runtime_error);
  p = problem("isres", 10);
  p.upper[1] = p.lower[1];
  EXPECT_THROW(dmc::plan::runSearch(p, j, eval, 1), std::runtime_error);
  p = problem("isres", 10);
  auto noFitness = [](const std::vector<std::vector<double>>& xs) { return std::vector<std::vector<double>>(xs.size(), {NAN, 0.0}); };
  EXPECT_THROW(dmc::plan::runSearch(p, j, noFitness, 1), std::logic_error);
}

}  // namespace
