// The planning file and the candidate -> motion mapping (tools/planner/planning.hpp): start values from
// the template, symmetric keys, rounding, the evaluation's shorter motion, and errors naming file and key.
#include "planning.hpp"
#include "report.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace {

using dmc::plan::Planning;

const std::string kPlanning = dmc::test::sourcePath("planning/sideways.yaml");

std::size_t var(const Planning& p, const std::string& name) {
  for (std::size_t i = 0; i < p.variables.size(); ++i)
    if (p.variables[i].name == name) return i;
  ADD_FAILURE() << "no variable " << name;
  return 0;
}

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

TEST(Planning, StartsFromTheTemplate) {
  const Planning p = dmc::plan::loadPlanning(kPlanning);
  ASSERT_EQ(p.variables.size(), 7u);
  // motions/sideways.yaml: 3 cm shift, 2 cm lift, the shift ending 1.6 s into the cycle, 3 cm hand lift.
  EXPECT_EQ(p.search.x0[var(p, "shift")], -0.03);
  EXPECT_EQ(p.search.x0[var(p, "lift")], 0.02);
  EXPECT_EQ(p.search.x0[var(p, "shift_end_s")], 1.6);
  EXPECT_EQ(p.search.x0[var(p, "hand_lift")], 0.03);
  EXPECT_EQ(p.search.x0[var(p, "shoulder_push_Nm")], 0.0);
  EXPECT_EQ(p.motionCycles, 4);
  EXPECT_EQ(p.evalCycles, 2);
  EXPECT_DOUBLE_EQ(p.goalY, -0.12);
}

TEST(Planning, CandidatesEditTheTemplate) {
  const Planning p = dmc::plan::loadPlanning(kPlanning);
  std::vector<double> x = p.search.x0;
  x[var(p, "shift")] = -0.04;
  x[var(p, "shift_end_s")] = 1.6013;  // step 0.002: 1.602
  x[var(p, "shoulder_push_Nm")] = 12.5;
  const auto shortEdits = dmc::plan::candidateEdits(p, x, false), fullEdits = dmc::plan::candidateEdits(p, x, true);
  EXPECT_TRUE(has(shortEdits, "cycles=2"));
  EXPECT_FALSE(has(fullEdits, "cycles=2"));
  EXPECT_TRUE(has(shortEdits, "cycle.5.hands.rarm_palm.1=-0.02")) << "the hand's half step follows the shift";
  EXPECT_TRUE(has(shortEdits, "cycle.2.tau.LARM_JOINT2=12.5"));

  const auto mo = dmc::sim::loadKeyframeMotion(p.motion, fullEdits);
  // 7 setup keyframes, 4 cycles of 10 (the shift's end is keyframe 2 of each), the end hold's.
  ASSERT_EQ(mo.keyframes.size(), 7u + 40u + 1u);
  const double cycleStart = mo.keyframes[6].t;
  const auto& shiftEnd = mo.keyframes[7 + 2];
  EXPECT_NEAR(shiftEnd.t - cycleStart, 1.602, 1e-12);
  EXPECT_NEAR(shiftEnd.root.y(), -0.04, 1e-15);
  EXPECT_NEAR(mo.keyframes[7 + 10 + 3].root.y(), -0.08, 1e-15) << "the second cycle shifts from where the first ended";
  auto tauOf = [](const dmc::sim::Keyframe& k, const std::string& joint) -> double {
    for (const auto& [j, v] : k.tau)
      if (j == joint) return v;
    return NAN;
  };
  EXPECT_EQ(tauOf(shiftEnd, "RARM_JOINT2"), 12.5);
  EXPECT_EQ(tauOf(mo.keyframes[7 + 3], "RARM_JOINT2"), 0.0) << "the fixed edit ends the push at the landing";
  const auto shortMo = dmc::sim::loadKeyframeMotion(p.motion, shortEdits);
  EXPECT_EQ(shortMo.keyframes.size(), 7u + 20u + 1u);
}

TEST(Planning, TheMotionYamlIsTheFullCandidate) {
  const Planning p = dmc::plan::loadPlanning(kPlanning);
  std::vector<double> x = p.search.x0;
  x[var(p, "lift")] = 0.025;
  const std::string file = dmc::test::scratchDir("planner_motion") + "/motion.yaml";
  std::ofstream(file) << dmc::plan::candidateMotionYaml(p, x);
  const auto a = dmc::sim::loadKeyframeMotion(file), b = dmc::sim::loadKeyframeMotion(p.motion, dmc::plan::candidateEdits(p, x, true));
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    EXPECT_EQ(a.keyframes[k].t, b.keyframes[k].t);
    EXPECT_EQ(a.keyframes[k].root, b.keyframes[k].root);
    EXPECT_EQ(a.keyframes[k].contacts, b.keyframes[k].contacts);
  }
}

void expectPlanningError(const std::string& from, const std::string& to, const std::string& what) {
  std::string text = dmc::test::readAll(kPlanning);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  // In a scratch folder, with the scenario and motion made absolute.
  for (const char* dir : {"../scenarios/", "../motions/"})
    for (std::size_t k; (k = text.find(dir)) != std::string::npos;) text.replace(k, std::strlen(dir), dmc::test::sourcePath(dir + 3));
  static const std::string scratch = dmc::test::scratchDir("planning_errors");
  const std::string file = scratch + "/planning.yaml";
  std::ofstream(file) << text;
  try {
    dmc::plan::loadPlanning(file);
    ADD_FAILURE() << "accepted: " << to;
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
  std::filesystem::remove(file);
}

TEST(Planning, ErrorsNameTheFileAndKey) {
  expectPlanningError("    lower: -0.045", "    lower: -0.025", "variables[0]: the start value -0.029999999999999999 is outside");
  expectPlanningError("{algorithm: esch,", "{algorithm: annealing,", "search.stages[0].algorithm: unknown");
  expectPlanningError("{algorithm: esch, evaluations: 176, population: 16}", "{algorithm: crs2, evaluations: 176, population: 6}",
                      "search.stages[0].population: CRS2 needs a population of at least the variables + 1 (8)");
  expectPlanningError("    - {algorithm: esch, evaluations: 176, population: 16}   # 16 parents, 24 offspring a generation\n", "",
                      "search.stages[0].algorithm: the first stage must be a global method");
  expectPlanningError("cycle.3.root.1: 1,", "cycle.3.rooot.1: 1,", "rooot");
  expectPlanningError("{cycle.2.root.1: 1,", "{cycle.2.rooot.1: 1,", "no number at cycle.2.rooot.1 in the template");
  expectPlanningError("cycle.5.hands.rarm_palm.1: 0.5", "cycle.50.hands.rarm_palm.1: 0.5", "'50' is not an item of that list");
  expectPlanningError("goal: {root_displacement_m: [0.0, -0.12]}", "goal: {root_displacement_m: [0.0]}", "goal.root_displacement_m: must be [x, y]");
  expectPlanningError("  cycles: 2 ", "  cycles: 5 ", "evaluation.cycles: must be a whole number 1 .. the motion's cycles (4)");
  expectPlanningError("weights: {goal: 10,", "weights: {goal: -1,", "weights.goal: must be >= 0");
  expectPlanningError("  - name: forward", "  - name: shift", "'shift' is already a variable");
  expectPlanningError("cycle.3.root.1: 1,", "cycle.3..root.1: 1,", "keys.cycle.3..root.1: 'cycle.3..root.1' has an empty key in its path");
}

TEST(Planning, AnInfeasibleCandidateIsInvalidNotAnError) {
  Planning p = dmc::plan::loadPlanning(kPlanning);
  // Let the shift end after the landing: the keyframe times no longer increase.
  const std::size_t i = var(p, "shift_end_s");
  p.variables[i].upper = 3.0;
  std::vector<double> x = p.search.x0;
  x[i] = 2.5;
  std::string failure;
  const std::vector<double> v = dmc::plan::evaluateCandidate(p, dmc::plan::loadEvaluationInputs(p), x, false, "", &failure);
  ASSERT_EQ(v.size(), static_cast<std::size_t>(dmc::plan::kTerms));
  EXPECT_EQ(v[dmc::plan::kInvalid], 1.0);
  EXPECT_EQ(v[dmc::plan::kFitness], p.weights.invalid);
  EXPECT_NE(failure.find("keyframe times must increase"), std::string::npos) << failure;
}

/// Parses `json` with Python's json module and checks that every one of `keys` (a path of object keys,
/// '/'-separated) holds the string in `expected`.
void expectJsonString(const std::string& json, const std::vector<std::string>& keys, const std::string& expected) {
  const std::string dir = dmc::test::scratchDir("json_parse");
  std::ofstream(dir + "/expected.txt", std::ios::binary) << expected;
  std::string paths;
  for (const auto& k : keys) paths += " " + k;
  const std::string cmd = "python3 -c 'import json, sys\n"
                          "d = json.load(open(sys.argv[1], encoding=\"utf-8\"))\n"
                          "e = open(sys.argv[2], encoding=\"utf-8\", newline=\"\").read()\n"
                          "for p in sys.argv[3:]:\n"
                          "    v = d\n"
                          "    for k in p.split(\"/\"): v = v[k]\n"
                          "    assert v == e, (p, v, e)' " + json + " " + dir + "/expected.txt" + paths;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Json, DmcCosimAndDmcPlanWriteNamesThatNeedEscaping) {
  // The one JSON writer behind summary.json (dmc-cosim, the planner's verification) and best.json: a
  // name with a quote, a backslash and a control character survives a real JSON parser in both.
  const std::string odd = "odd \"name\" \\ with\ta tab";
  const std::string scratch = dmc::test::scratchDir("json_escaping");

  auto robot = std::make_shared<dmc::sim::Robot>(*dmc::sim::Robot::load(dmc::test::sourcePath("robots/dmc_jaxon/robot.yaml")));
  robot->model.name = odd;
  dmc::sim::Scenario s = dmc::sim::loadScenario(dmc::test::sourcePath("scenarios/sitting.yaml"));
  s.duration = 0.01;
  dmc::sim::RunOptions o;
  o.outDir = scratch + "/" + odd;  // a run folder whose path needs escaping too
  o.writeLog = false;
  dmc::sim::runScenario(*robot, s, o);
  std::filesystem::copy_file(o.outDir + "/summary.json", scratch + "/summary.json");
  expectJsonString(scratch + "/summary.json", {"robot/name"}, odd);

  const Planning p = dmc::plan::loadPlanning(kPlanning);
  dmc::plan::SearchResult res;
  res.x = p.search.x0;
  dmc::plan::BestReport best;
  best.planningPath = scratch + "/" + odd + "/planning.yaml";
  best.planning = &p;
  best.result = &res;
  best.searchValues.assign(dmc::plan::kTerms, 0.5);
  best.verified = true;
  best.verification.assign(dmc::plan::kTerms, NAN);  // not finite: null, still JSON
  best.verificationFailure = odd;
  dmc::plan::writeBestJson(scratch + "/best.json", best);
  expectJsonString(scratch + "/best.json", {"verification_failure"}, odd);
  expectJsonString(scratch + "/best.json", {"planning"}, best.planningPath);
}

}  // namespace
