// Planning files (tools/planner/planning.hpp): mistakes are ConfigError naming the file and the key, and the
// problem holds its motion template, read once, that every candidate edits.
#include "planning.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

namespace {

const std::string kTiny = dmc::test::sourcePath("tests/data/planning_tiny.yaml");

std::string replaced(std::string s, const std::string& a, const std::string& b) {
  const auto at = s.find(a);
  EXPECT_NE(at, std::string::npos) << a;
  return at == std::string::npos ? s : s.replace(at, a.size(), b);
}

void expectPlanningError(const std::string& name, const std::string& text, const std::vector<std::string>& parts) {
  // In a scratch folder, with the scenario and motion paths made absolute.
  static const std::string dir = dmc::test::scratchDir("planning_files");
  const std::string p = dir + "/" + name;
  std::string t = replaced(text, "scenario: ../../scenarios/", "scenario: " + dmc::test::sourcePath("scenarios/"));
  t = replaced(t, "motion: motion_tiny.yaml", "motion: " + dmc::test::sourcePath("tests/data/motion_tiny.yaml"));
  std::ofstream(p) << t;
  try {
    dmc::plan::loadPlanning(p);
    ADD_FAILURE() << name << " loaded";
  } catch (const dmc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(PlanningFile, MistakesAreConfigErrorsNamingTheFileAndTheKey) {
  const std::string good = dmc::test::readAll(kTiny);
  expectPlanningError("planning_typo_seed.yaml", replaced(good, "  seed: 3", "  seeed: 3"), {"search.seeed", "unknown key"});
  expectPlanningError("planning_bad_goal.yaml", replaced(good, "[0.0, -0.004]", "[0.0]"), {"goal.root_displacement_m"});
  expectPlanningError("planning_bad_stage.yaml", replaced(good, "algorithm: isres", "algorithm: sbplx"),
                      {"search.stages[0].algorithm", "global"});
  expectPlanningError("planning_bad_weight.yaml", good + "weights: {goal: -1}\n", {"weights.goal", ">= 0"});
  expectPlanningError("planning_bad_key.yaml", replaced(good, "cycle.1.root.1: 1", "cycle..root.1: 1"), {"empty key"});
}

namespace {
/// The tiny planning with a robust section, in a scratch folder (absolute paths).
std::string robustPlanning(const std::string& name, const std::string& robust) {
  static const std::string dir = dmc::test::scratchDir("planning_robust");
  std::string t = dmc::test::readAll(kTiny);
  t = replaced(t, "scenario: ../../scenarios/", "scenario: " + dmc::test::sourcePath("scenarios/"));
  t = replaced(t, "motion: motion_tiny.yaml", "motion: " + dmc::test::sourcePath("tests/data/motion_tiny.yaml"));
  const std::string path = dir + "/" + name;
  std::ofstream(path) << t << "robust: " << robust << "\n";
  return path;
}
const std::string kBudget = dmc::test::sourcePath("scenarios/fragments/error_budget.yaml");
}  // namespace

TEST(PlanningFile, RobustMistakesNameTheirKey) {
  const std::string good = dmc::test::readAll(kTiny);
  expectPlanningError("planning_robust_zero.yaml", good + "robust: {conditions: 0, budget: " + kBudget + "}\n",
                      {"robust.conditions"});
  expectPlanningError("planning_robust_file.yaml", good + "robust: {conditions: 2, budget: no_such_budget.yaml}\n",
                      {"robust.budget", "no such file"});
  expectPlanningError("planning_robust_fitness.yaml", good + "robust: {conditions: 2, budget: " + kBudget + ", fitness: median}\n",
                      {"robust.fitness", "worst or mean"});
}

// Robust evaluation: each candidate under K plants drawn from the budget (seeds seed + 1 .. seed + K); the
// fitness is the worst condition's values, or each value's mean; the verification stays nominal.
TEST(PlanningFile, ARobustEvaluationIsTheWorstOrTheMeanOfItsConditions) {
  for (const char* fitness : {"worst", "mean"}) {
    const dmc::plan::Planning p = dmc::plan::loadPlanning(
        robustPlanning(std::string("robust_") + fitness + ".yaml", "{conditions: 2, budget: " + kBudget + ", fitness: " + fitness + ", seed: 40}"));
    ASSERT_EQ(p.robust.conditions, 2);
    const std::vector<std::string> e = dmc::plan::conditionEdits(p, 2);
    EXPECT_NE(std::find(e.begin(), e.end(), "plant_errors.seed=42"), e.end());
    EXPECT_NE(std::find(e.begin(), e.end(), "plant_errors.budget.mass_scale=0.05"), e.end());
    const dmc::plan::EvaluationInputs in = dmc::plan::loadEvaluationInputs(p);
    ASSERT_EQ(in.conditions.size(), 2u);
    const std::vector<double> robust = dmc::plan::evaluateCandidate(p, in, p.search.x0, false);
    std::vector<std::vector<double>> each;
    for (const auto& s : in.conditions) {
      dmc::plan::EvaluationInputs one{s, {}, in.robot};
      each.push_back(dmc::plan::evaluateCandidate(p, one, p.search.x0, false));
    }
    const dmc::plan::EvaluationInputs nominal{in.scenario, {}, in.robot};
    const std::vector<double> v0 = dmc::plan::evaluateCandidate(p, nominal, p.search.x0, false);
    EXPECT_NE(each[0][dmc::plan::kDy], v0[dmc::plan::kDy]) << "a perturbed plant moves differently";
    EXPECT_NE(each[0][dmc::plan::kDy], each[1][dmc::plan::kDy]) << "two draws, two plants";
    for (int t = 0; t < dmc::plan::kTerms; ++t) {
      const double expect = std::string(fitness) == "mean" ? 0.5 * (each[0][t] + each[1][t])
                            : each[0][0] >= each[1][0]     ? each[0][t]
                                                           : each[1][t];
      EXPECT_DOUBLE_EQ(robust[static_cast<std::size_t>(t)], expect) << fitness << " " << dmc::plan::kTermNames[t];
    }
  }
}

TEST(PlanningFile, TheCandidatesEditTheTemplateReadOnce) {
  const dmc::plan::Planning p = dmc::plan::loadPlanning(kTiny);
  EXPECT_EQ(p.motionTemplate.path(), p.motion);
  EXPECT_EQ(p.motionCycles, static_cast<int>(*p.motionTemplate.number("cycles")));
  const std::vector<double> x = p.search.x0;
  const std::string yaml = dmc::plan::candidateMotionYaml(p, x);
  EXPECT_NE(yaml.find(p.motionTemplate.yamlWithEdits(dmc::plan::candidateEdits(p, x, true))), std::string::npos);
  const auto a = p.motionTemplate.withEdits(dmc::plan::candidateEdits(p, x, false));
  const auto b = dmc::sim::loadKeyframeMotion(p.motion, dmc::plan::candidateEdits(p, x, false));
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (std::size_t i = 0; i < a.keyframes.size(); ++i) {
    EXPECT_EQ(a.keyframes[i].t, b.keyframes[i].t);
    EXPECT_EQ(a.keyframes[i].root, b.keyframes[i].root);
    EXPECT_EQ(a.keyframes[i].tau, b.keyframes[i].tau);
  }
}

// dmc-plan --set: edits of the planning file before it is read (a robust section added to a nominal
// planning, a value changed); a bad edit is an error naming the file, the edits and the key.
TEST(PlanningFile, EditsApplyBeforeTheFileIsRead) {
  const std::string path = robustPlanning("edited.yaml", "{conditions: 2, budget: " + kBudget + "}");
  const dmc::plan::Planning nominal =
      dmc::plan::loadPlanning(path, {"robust={conditions: 3, budget: " + kBudget + ", fitness: mean}"});
  EXPECT_EQ(nominal.robust.conditions, 3);
  EXPECT_EQ(dmc::plan::loadPlanning(path).robust.conditions, 2);
  try {
    dmc::plan::loadPlanning(path, {"search.seeed=4"});
    ADD_FAILURE() << "a misspelt edit loaded";
  } catch (const dmc::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("edited.yaml (with --set edits)"), std::string::npos) << what;
    EXPECT_NE(what.find("search.seeed"), std::string::npos) << what;
  }
}
