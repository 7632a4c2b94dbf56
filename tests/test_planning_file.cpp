// Planning files (tools/planner/planning.hpp): mistakes are ConfigError naming the file and the key, and the
// problem holds its motion template, read once, that every candidate edits.
#include "planning.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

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
