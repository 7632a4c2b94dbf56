// dmc-plan's result files that are JSON (best.json, rank_check.json), through the one JSON writer
// (src/config/json.hpp) that dmc-cosim's summary.json uses too.
#pragma once

#include "planning.hpp"
#include "search.hpp"

#include <string>
#include <vector>

namespace dmc::plan {

/// What best.json records of a search.
struct BestReport {
  std::string planningPath;
  const Planning* planning = nullptr;
  const SearchResult* result = nullptr;
  std::size_t resumedAfter = 0;  ///< evaluations taken from the journal of an earlier run
  double searchWall = 0.0;       ///< s
  unsigned workers = 1;          ///< threads per process
  int processes = 1;
  std::vector<double> searchValues;  ///< the search's own evaluation of the best candidate (kTerms values)
  bool verified = false;             ///< the best candidate was run in full:
  std::vector<double> verification;  ///< its values
  std::string verificationFailure;   ///< why it is invalid, if it is
};

void writeBestJson(const std::string& path, const BestReport& r);
void writeRankCheckJson(const std::string& path, std::size_t candidates, double spearman, double wall);

}  // namespace dmc::plan
