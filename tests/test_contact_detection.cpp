// Contact detection in the co-simulation (dmc::ContactDetectionConfig, issue 16; its timing is tested on exact
// data in test_estimator.cpp; its scenario keys in test_scenario.cpp): the log's contact states.
#include "test_support.hpp"

#include "run.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

using namespace dmc;

namespace {

/// log.csv as named columns.
struct Log {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& c) const {
    const auto i = static_cast<std::size_t>(std::find(head.begin(), head.end(), c) - head.begin());
    EXPECT_LT(i, head.size()) << c;
    return i;
  }
};

Log readLog(const std::string& path) {
  Log l;
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  for (std::stringstream ss(line); std::getline(ss, cell, ',');) l.head.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (std::stringstream ss(line); std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    l.rows.push_back(std::move(v));
  }
  return l;
}

/// A short torque-controlled sitting run with the left thigh left out of the plan (it carries load anyway).
Log leftThighUnplanned(bool detect, const std::string& name) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"),
                                      {"controller.contacts=[rarm_palm, larm_palm, rleg_thigh_back]",
                                       std::string("controller.contact_detection.enabled=") + (detect ? "true" : "false")});
  s.duration = 1.0;
  const std::string dir = test::scratchDir(name);
  EXPECT_FALSE(sim::runScenario(s, dir).fell);
  return readLog(dir + "/log.csv");
}

}  // namespace

// log.csv's <contact>_detected columns are the states the online system used: without detection the plan's
// at every sample; with it, the unplanned but loaded left thigh is found (OnlineSystem's own test times it).
TEST(ContactDetection, TheLogShowsTheStatesTheControllerUsed) {
  for (bool detect : {false, true}) {
    const Log l = leftThighUnplanned(detect, detect ? "detection_on" : "detection_off");
    const std::size_t t = l.col("t_s"), det = l.col("lleg_thigh_back_detected"), plan = l.col("lleg_thigh_back_in_contact_plan"),
                      ft = l.col("lleg_thigh_back_fz_true_N");
    double loadedLate = 0, detectedLate = 0, n = 0;
    for (const auto& v : l.rows) {
      if (!detect) {
        ASSERT_EQ(v[det], v[plan]);
      }
      if (v[t] < 0.5) continue;
      n += 1;
      loadedLate += v[ft] > 20.0;
      detectedLate += v[det];
    }
    EXPECT_GT(loadedLate, 0.9 * n);  // the thigh carries load all along
    if (detect) {
      EXPECT_GT(detectedLate, 0.9 * n);
    } else {
      EXPECT_EQ(detectedLate, 0.0);
    }
  }
}
