#include "report.hpp"

#include "../../src/config/json.hpp"

#include <dmc/errors.hpp>

#include <fstream>

namespace dmc::plan {
namespace {

void terms(config::JsonWriter& w, const std::vector<double>& v) {
  w.beginObject();
  for (int t = 0; t < kTerms; ++t) w.member(kTermNames[t], v.at(static_cast<std::size_t>(t)));
  w.end();
}

}  // namespace

void writeBestJson(const std::string& path, const BestReport& r) {
  const Planning& p = *r.planning;
  const SearchResult& res = *r.result;
  std::ofstream js(path);
  config::JsonWriter w(js);
  w.beginObject(true).member("planning", r.planningPath).member("seed", p.search.seed);
  w.key("stages").beginArray();
  for (std::size_t s = 0; s < p.search.stages.size(); ++s) {
    w.beginObject().member("algorithm", p.search.stages[s].algorithm).member("evaluations", p.search.stages[s].evaluations);
    w.member("nlopt_result", s < res.nloptResult.size() ? res.nloptResult[s] : 0).end();
  }
  w.end().member("evaluations", res.evaluations).member("resumed_after", r.resumedAfter);
  w.member("discarded_speculative", res.discarded).member("batches", res.rounds).member("search_wall_s", r.searchWall);
  w.member("workers", r.workers).member("processes", r.processes);
  // The search's evaluations: nominal, or each candidate under robust.conditions perturbed plants.
  w.key("robust").beginObject().member("conditions", p.robust.conditions);
  if (p.robust.conditions > 0)
    w.member("budget", p.robust.budgetAsGiven).member("fitness", std::string(p.robust.worst ? "worst" : "mean"));
  w.end();
  w.key("variables").beginObject();
  for (std::size_t i = 0; i < p.variables.size(); ++i) w.member(p.variables[i].name, res.x[i]);
  w.end().key("search_evaluation");
  terms(w, r.searchValues);
  if (r.verified) {
    w.key("verification");
    terms(w, r.verification);
    if (!r.verificationFailure.empty()) w.member("verification_failure", r.verificationFailure);
  }
  w.end();
  if (!js) throw RuntimeError(path + ": cannot be written");
}

void writeRankCheckJson(const std::string& path, std::size_t candidates, double spearman, double wall) {
  std::ofstream js(path);
  config::JsonWriter(js).beginObject().member("candidates", candidates).member("spearman", spearman).member("wall_s", wall).end();
  if (!js) throw RuntimeError(path + ": cannot be written");
}

}  // namespace dmc::plan
