// Bad input in the simulator's layers (test_bad_input.cpp has the library's): a plan file's negative f_max,
// a scenario's repeated contact, and commands beyond a joint's range.
#include "test_support.hpp"

#include "metrics.hpp"
#include "online_layer.hpp"
#include "plan.hpp"
#include "recorder.hpp"
#include "run.hpp"
#include "robot.hpp"
#include "scenario.hpp"
#include "simulation.hpp"
#include "keyframes.hpp"
#include "table_mesh.hpp"

#include "sitting_fixture.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

using namespace dmc;

// 2. A negative f_max in a plan file is refused naming the file, the line and the column.
TEST(BadInputSim, APlanFilesNegativeFzMaxNamesLineAndColumn) {
  const Model& m = test::dmcJaxon();
  sim::PlanTrajectory plan;
  plan.dt = 0.01;
  plan.samples.assign(3, staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts()));
  const Index k = m.contactId("lleg_thigh_back");
  plan.samples[2].contacts[k].fzMax = -1.0;
  const std::string p = test::scratchDir("bad_input_sim") + "/neg_fzmax.csv";
  sim::writePlanCsv(m, plan, p);
  const std::string text = test::readAll(p);
  const int lastLine = static_cast<int>(std::count(text.begin(), text.end(), '\n'));  // the file ends with one
  try {
    sim::readPlanCsv(m, p);
    ADD_FAILURE() << "read";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const std::string& part : {std::string("neg_fzmax.csv: line ") + std::to_string(lastLine), std::string("lleg_thigh_back_fzmax_N"),
                                   std::string("negative")})
      EXPECT_NE(msg.find(part), std::string::npos) << part << " not in: " << msg;
  }
  plan.samples[2].contacts[k].fzMax = 0.0;  // a released contact's limit: fine
  sim::writePlanCsv(m, plan, p);
  EXPECT_NO_THROW(sim::readPlanCsv(m, p));
}

// 4. A contact named twice in controller.contacts is refused before the run.
TEST(BadInputSim, AScenarioContactNamedTwiceIsRefused) {
  const sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"),
                                            {"controller.contacts=[rarm_palm, larm_palm, rarm_palm, lleg_thigh_back]"});
  const std::shared_ptr<const sim::Robot> robot = sim::Robot::load(s.robot);
  try {
    sim::prepareRun(*robot, s);
    ADD_FAILURE() << "prepared";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.contacts[2]: 'rarm_palm' is named twice (also at [0])"), std::string::npos)
        << e.what();
  }
}

// 11. Commands beyond a joint's range saturate at it (they were sent as 0 when the fixed-point conversion
// failed): torque at the effort limit, q_ref at the position limit, the rate at the velocity limit.
TEST(BadInputSim, TheOnlineLayerSaturatesCommandsAtTheJointsRange) {
  const Model& m = test::dmcJaxon();
  const sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"));
  sim::PlanTrajectory plan;
  plan.dt = 0.01;
  PlanSample p = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  const Index b0 = m.actuated[0], b1 = m.actuated[1], b2 = m.actuated[2];
  p.tau = VecX::Zero(m.numActuated());
  p.tau[0] = 1e6;                                          // beyond Q16's 32768 N m
  p.q[m.idxQ[b1]] = m.upperPositionLimit[m.idxQ[b1]] + 0.5;  // beyond the joint's range
  p.v[m.idxV[b2]] = -1e3;
  plan.samples.assign(2, p);
  plan.samples[0].q[m.idxQ[b1]] = m.upperPositionLimit[m.idxQ[b1]];  // q0 in range
  plan.samples[0].v[m.idxV[b2]] = 0.0;
  sim::OnlineLayer layer(m, s.controller, plan);
  std::vector<dmc_fw_state_frame> joints(static_cast<std::size_t>(m.numActuated()));
  sim::SensorReadings r;
  r.forceSensors.assign(m.forceSensors.size(), Vec6::Zero());
  std::vector<dmc_fw_command> cmd(joints.size());
  layer.update(plan.duration(), joints, r, cmd);
  auto q16 = [](double v) {
    int32_t out = 0;
    EXPECT_EQ(dmc_fw_to_q(v, 16, &out), 0);
    return out;
  };
  int32_t q24 = 0;
  ASSERT_EQ(dmc_fw_to_q(m.upperPositionLimit[m.idxQ[b1]], 24, &q24), 0);
  ASSERT_TRUE(std::isfinite(m.effortLimit[m.idxV[b0]]));
  EXPECT_EQ(cmd[0].tau_ref_q16, q16(m.effortLimit[m.idxV[b0]]));
  EXPECT_EQ(cmd[1].q_ref_q24, q24);
  EXPECT_EQ(cmd[2].dq_ref_q16, q16(-m.velocityLimit[m.idxV[b2]]));
  EXPECT_EQ(layer.conversionFailures(), 0);
}

// 7. A refused plan sample in a run is counted where an engineer reads the run (summary.json's "online",
// from sim::Metrics): one refused period of four, nothing else held or failed.
TEST(BadInputSim, ARunCountsTheOnlineLayersRefusals) {
  const Model& m = test::dmcJaxon();
  const sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"));
  sim::PlanTrajectory plan;
  plan.dt = 0.01;
  plan.samples.assign(6, staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts()));
  plan.samples[2].q[m.idxQ[m.actuated[4]]] = NAN;  // every instant between samples 1 and 3 is refused
  sim::OnlineLayer layer(m, s.controller, plan);
  std::vector<dmc_fw_state_frame> joints(static_cast<std::size_t>(m.numActuated()));
  sim::SensorReadings r;
  r.forceSensors.assign(m.forceSensors.size(), Vec6::Zero());
  r.imus.assign(m.imus.size(), sim::ImuReading{Vec3(0, 0, 9.80665), Vec3::Zero()});  // at rest, upright
  std::vector<dmc_fw_command> cmd(joints.size());
  const VecX q = plan.samples[0].q, v = VecX::Zero(m.nv), tau = VecX::Zero(m.numActuated());
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  const std::vector<sim::ContactTruth> truth;
  sim::Metrics metrics(m, m.actuated, true, sim::MetricsOptions{});
  for (double t : {0.0, 0.005, 0.025, 0.045}) {
    layer.update(t, joints, r, cmd);
    metrics.frame(sim::Frame{t, joints, r, q, v, d, truth, tau, &layer});
    EXPECT_EQ(layer.system().log().planRefused, t == 0.025) << t;
  }
  const sim::OnlineHealth h = metrics.values().online;
  EXPECT_EQ(h.periods, 4);
  EXPECT_EQ(h.planRefusals, 1);
  EXPECT_EQ(h.heldJointSamples, 0);
  EXPECT_EQ(h.nonFiniteForceSensors, 0);
  EXPECT_EQ(h.commandConversionFailures, 0);
  // summary.json carries the counters and their must-be-zero sum (what the experiments check).
  sim::RunSummary summary;
  static_cast<sim::MotionMetrics&>(summary) = metrics.values();
  const std::shared_ptr<const sim::Robot> robot = sim::Robot::load(s.robot);
  const std::string path = test::scratchDir("online_refusal_summary") + "/summary.json";
  sim::writeSummaryJson(path, sim::prepareRun(*robot, s), summary);
  const std::string js = test::readAll(path);
  for (const char* key : {"\"periods\": 4", "\"plan_refusals\": 1", "\"held_joint_samples\": 0", "\"must_be_zero_total\": 1"})
    EXPECT_NE(js.find(key), std::string::npos) << key << " in " << js;
}

// An unbounded limit saturates one count inside int32's rails: the firmware rejects a field on a rail as a
// sender's NaN (so the joint would keep its last command), and a non-finite value is refused untouched.
TEST(BadInputSim, AnUnboundedCommandSaturatesOneCountInsideTheRails) {
  const double inf = std::numeric_limits<double>::infinity();
  int32_t out = 7;
  ASSERT_TRUE(sim::saturatedToQ(1e300, -inf, inf, 16, out));
  EXPECT_EQ(out, INT32_MAX - 1);
  ASSERT_TRUE(sim::saturatedToQ(-1e300, -inf, inf, 16, out));
  EXPECT_EQ(out, INT32_MIN + 1);
  ASSERT_TRUE(sim::saturatedToQ(2.5, -1.0, 1.0, 24, out));
  EXPECT_EQ(out, 1 << 24);
  out = 7;
  EXPECT_FALSE(sim::saturatedToQ(std::nan(""), -inf, inf, 16, out));
  EXPECT_EQ(out, 7);
}

// 3. A --set edit whose value repeats a key is refused like a file's, naming the edit and the key.
TEST(BadInputSim, ASetEditWithADuplicateKeyIsRefused) {
  try {
    sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"), {"scene={table: true, table: false}"});
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("--set scene={table: true, table: false}: line 1: key 'table' appears twice"), std::string::npos) << msg;
  }
}

// 5. Sizes that hung or overflowed instead of being refused: a table mesh of 3e-4 m faces (setup did not end
// in 90 s; 1e-6 exhausted memory), a command latency of 3e9 ticks (cast to int, undefined; its message said
// "must be positive"), and a motion keyframe naming a contact twice (two shares of the weight on one
// wrench, as the static plan and the scenario refuse), and a plan of half a billion samples.
TEST(BadInputSim, MeshSizeLatencyAndRepeatedKeyframeContactsAreRefused) {
  auto expectConfigError = [](auto&& f, const std::vector<std::string>& parts) {
    try {
      f();
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << p << " not in: " << e.what();
    }
  };
  const Vec3 half(0.4, 0.6, 0.05);  // the scenarios' table
  expectConfigError([&] { sim::brickMesh(half, 3e-4, sim::MeshTriangulation::Diagonal); },
                    {"scene.table.mesh_edge_length", "resolution of 2000", "at most 300"});
  EXPECT_NO_THROW(sim::brickMesh(half, 0.002, sim::MeshTriangulation::Centroid));  // at the bound (300)
  const std::string sitting = test::sourcePath("scenarios/sitting.yaml");
  expectConfigError([&] { sim::loadScenario(sitting, {"timing.command_latency_ticks=3e9"}); },
                    {"command_latency_ticks", "must be a whole number in [0, 1e9]"});
  std::string motion = test::readAll(test::sourcePath("tests/data/motion_tiny.yaml"));
  const std::string once = "contacts: [rarm_palm, larm_palm,", twice = "contacts: [rarm_palm, larm_palm, rarm_palm,";
  ASSERT_NE(motion.find(once), std::string::npos);
  motion.replace(motion.find(once), once.size(), twice);
  const std::string path = test::scratchDir("bad_input_sim") + "/motion_twice.yaml";
  std::ofstream(path) << motion;
  expectConfigError([&] { sim::loadKeyframeMotion(path); }, {"motion_twice.yaml", "contact 'rarm_palm' is named twice"});
  // A dt of 1e-9 s asked for half a billion samples (bad_alloc, no key named): at most a million.
  const Model& m = test::dmcJaxon();
  const sim::KeyframeMotion fine = sim::loadKeyframeMotion(test::sourcePath("tests/data/motion_tiny.yaml"), {"dt=1.0e-9"});
  expectConfigError([&] { sim::planFromKeyframes(m, fine, test::sittingLikeConfiguration(m)); }, {"motion_tiny.yaml", "dt", "at most 1e6"});
}
