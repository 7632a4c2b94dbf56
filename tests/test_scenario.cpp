// Scenario files and runs: errors name the file and key; the same seed gives a bit-identical log.
#include "test_support.hpp"

#include "posture.hpp"
#include "recorder.hpp"
#include "run.hpp"
#include "simulation.hpp"

#include <dmc/static_plan.hpp>

#include <dmc/forward_kinematics.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

using namespace dmc;

namespace {
std::string scenarioText() { return test::readAll(test::sourcePath("scenarios/sitting.yaml")); }
std::string writeScenario(const std::string& name, const std::string& text) {
  // In a scratch folder, with the robot path (relative to scenarios/) made absolute.
  static const std::string dir = test::scratchDir("scenarios");
  const std::string p = dir + "/" + name;
  std::string t = text;
  const std::string from = "robot: ../robots/", to = "robot: " + test::sourcePath("robots/");
  if (t.find(from) != std::string::npos) t.replace(t.find(from), from.size(), to);
  std::ofstream(p) << t;
  return p;
}
void expectScenarioError(const std::string& name, const std::string& text, const std::vector<std::string>& parts) {
  const std::string p = writeScenario(name, text);
  try {
    sim::loadScenario(p);
    ADD_FAILURE() << name << " loaded";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  }
}
/// Loading `path` with one --set edit must throw ConfigError whose message holds every part.
void expectEditError(const std::string& path, const std::string& edit, const std::vector<std::string>& parts) {
  try {
    sim::loadScenario(path, {edit});
    ADD_FAILURE() << edit << " loaded";
  } catch (const ConfigError& e) {
    for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}
std::string replaced(std::string s, const std::string& a, const std::string& b) {
  const auto p = s.find(a);
  EXPECT_NE(p, std::string::npos) << a;
  return p == std::string::npos ? s : s.replace(p, a.size(), b);
}
}  // namespace

TEST(Scenario, TheDefaultLoads) {
  const sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting.yaml"));
  EXPECT_DOUBLE_EQ(s.duration, 10.0);
  EXPECT_EQ(s.cosim.ticksPerMechanicalStep, 20);
  EXPECT_EQ(s.controller.mode, DMC_FW_MODE_POSITION);
  EXPECT_TRUE(std::filesystem::exists(s.robot));
  // The resolved scenario is itself a valid scenario that resolves to the same text.
  auto body = [](const std::string& text) { return text.substr(text.find('\n')); };  // after "# resolved from"
  const std::string once = sim::resolvedScenarioYaml(s);
  const std::string p = writeScenario("resolved.yaml", once);
  EXPECT_EQ(body(sim::resolvedScenarioYaml(sim::loadScenario(p))), body(once));
}

// Every scenario of scenarios/: read, written resolved, that read again and written again gives the same
// text (the section readers and writers agree), and the two reads agree in every value a run uses.
TEST(Scenario, EveryScenarioRoundTripsThroughItsResolvedYaml) {
  auto body = [](const std::string& text) { return text.substr(text.find('\n')); };  // after "# resolved from"
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const std::string name = entry.path().filename().string();
    const sim::Scenario a = sim::loadScenario(entry.path().string());
    const std::string once = sim::resolvedScenarioYaml(a);
    const sim::Scenario b = sim::loadScenario(writeScenario("roundtrip_" + name, once));
    const std::string twice = sim::resolvedScenarioYaml(b);
    EXPECT_EQ(body(twice), body(once)) << name;
    EXPECT_EQ(b.robot, a.robot) << name;
    EXPECT_EQ(b.planKeyframes, a.planKeyframes) << name;
    EXPECT_EQ(b.planFile, a.planFile) << name;
    EXPECT_EQ(b.duration, a.duration) << name;
    EXPECT_EQ(b.seed, a.seed) << name;
    EXPECT_EQ(b.cosim.seed, a.cosim.seed) << name;
    EXPECT_EQ(b.initialJoints, a.initialJoints) << name;
    EXPECT_EQ(b.pendulumAim, a.pendulumAim) << name;
    EXPECT_EQ(b.metricsStart, a.metricsStart) << name;
    EXPECT_EQ(b.scene.table.topCenter, a.scene.table.topCenter) << name;
    EXPECT_EQ(b.scene.table.size, a.scene.table.size) << name;
    EXPECT_EQ(b.scene.robotMaterial.stiffness, a.scene.robotMaterial.stiffness) << name;
    EXPECT_EQ(b.scene.environmentMaterial.dynamicFriction, a.scene.environmentMaterial.dynamicFriction) << name;
    ASSERT_EQ(b.scene.pendulums.size(), a.scene.pendulums.size()) << name;
    for (std::size_t k = 0; k < a.scene.pendulums.size(); ++k) {
      EXPECT_EQ(b.scene.pendulums[k].pivot, a.scene.pendulums[k].pivot) << name;
      EXPECT_EQ(b.scene.pendulums[k].releaseAngle, a.scene.pendulums[k].releaseAngle) << name;
      EXPECT_EQ(b.scene.pendulums[k].material.has_value(), a.scene.pendulums[k].material.has_value()) << name;
    }
    ASSERT_EQ(b.scene.sensorPlanes.size(), a.scene.sensorPlanes.size()) << name;
    for (std::size_t k = 0; k < a.scene.sensorPlanes.size(); ++k)
      EXPECT_EQ(b.scene.sensorPlanes[k].outward, a.scene.sensorPlanes[k].outward) << name;
    EXPECT_EQ(b.scene.disturbances.size(), a.scene.disturbances.size()) << name;
    EXPECT_EQ(b.cosim.tickRate, a.cosim.tickRate) << name;
    EXPECT_EQ(b.cosim.commandLatencyTicks, a.cosim.commandLatencyTicks) << name;
    EXPECT_EQ(b.cosim.frictionCompBand, a.cosim.frictionCompBand) << name;
    EXPECT_EQ(b.cosim.sensors.gyroBiasRadps, a.cosim.sensors.gyroBiasRadps) << name;
    EXPECT_EQ(b.controller.mode, a.controller.mode) << name;
    EXPECT_EQ(b.controller.compliance, a.controller.compliance) << name;
    EXPECT_EQ(b.controller.contacts, a.controller.contacts) << name;
    EXPECT_EQ(b.controller.freeContacts, a.controller.freeContacts) << name;
    EXPECT_EQ(b.controller.zmpHeightContacts, a.controller.zmpHeightContacts) << name;
    EXPECT_EQ(b.controller.contactTimingOffset, a.controller.contactTimingOffset) << name;
    EXPECT_EQ(b.controller.kpMax, a.controller.kpMax) << name;
  }
  EXPECT_GE(files, 5);
}

TEST(Scenario, MistakesNameTheFileAndTheKey) {
  const std::string s = scenarioText();
  expectScenarioError("unknown_top.yaml", s + "colour: blue\n", {"colour", "unknown key"});
  expectScenarioError("unknown_timing.yaml", replaced(s, "tick_rate: 40000", "tick_rate: 40000, jitter: 3"), {"timing.jitter"});
  expectScenarioError("bad_duration.yaml", replaced(s, "duration: 10.0", "duration: -1"), {"duration", "> 0"});
  expectScenarioError("bad_ticks.yaml", replaced(s, "ticks_per_frame: 80", "ticks_per_frame: 2.5"), {"timing.ticks_per_frame"});
  expectScenarioError("bad_mode.yaml", replaced(s, "mode: position", "mode: flying"), {"controller.mode", "flying"});
  expectScenarioError("bad_robot.yaml", replaced(s, "dmc_jaxon/robot.yaml", "nobody/robot.yaml"), {"robot", "does not exist"});
  expectScenarioError("bad_friction.yaml", replaced(s, "static_friction: 0.8, dynamic_friction: 0.6", "static_friction: 0.5, dynamic_friction: 0.6"),
                      {"scene.robot_material", "dynamic_friction"});
  expectScenarioError("bad_size.yaml", replaced(s, "size: [0.8, 1.2, 0.1]", "size: [0.8, 1.2]"), {"scene.table.size"});
  expectScenarioError("syntax.yaml", s + "scene: [\n", {"YAML"});
  expectScenarioError("bad_body.yaml", s + "bodies:\n  - {name: b, type: rocket, mass: 1, radius: 0.1, pivot: [0, 0, 2], length: 1}\n",
                      {"bodies[0].type", "rocket"});
  expectScenarioError("short_rod.yaml", s + "bodies:\n  - {name: b, type: pendulum, mass: 1, radius: 0.1, pivot: [0, 0, 2], length: 0.05}\n",
                      {"bodies[0].length", "radius"});
  expectScenarioError("no_force.yaml", s + "disturbances:\n  - {link: BODY, start: 1.0, duration: 0.1}\n",
                      {"disturbances[0].force", "missing"});
  expectScenarioError("bad_mode_list.yaml", replaced(s, "mode: position", "mode: [position]"), {"controller.mode"});
  expectScenarioError("bad_noise.yaml", replaced(s, "force_noise_N: 1.0", "force_noise_N: -1.0"), {"sensors.force_noise_N", ">= 0"});
  expectScenarioError("unknown_sensor.yaml", replaced(s, "gyro_bias_radps: 0.002", "gyro_bias_radps: 0.002, magnetometer: 1"),
                      {"sensors.magnetometer", "unknown key"});
  expectScenarioError("bad_contact.yaml", replaced(s, "contact: analytic", "contact: voxels"), {"plant.contact", "analytic or mesh"});
  expectScenarioError("bad_armature.yaml", replaced(s, "armature_solve: step", "armature_solve: never"),
                      {"plant.armature_solve", "step or stage"});
  expectScenarioError("bad_integrator.yaml", replaced(s, "integrator: implicit_euler", "integrator: rk4"),
                      {"plant.integrator", "rk3, semi_implicit_euler, implicit_euler or ros2"});
  expectScenarioError("unknown_plant.yaml", replaced(s, "integrator: implicit_euler", "integrator: rk3, solver: cg"),
                      {"plant.solver", "unknown key"});
  // The contact-implicit integrators need the analytic contact's damping.
  expectScenarioError("implicit_mesh.yaml", replaced(s, "contact: analytic", "contact: mesh"),
                      {"plant", "implicit_euler needs contact: analytic"});
}

// Every boolean key reads the YAML 1.2 core schema's booleans and nothing else: YAML 1.1's yes/no/on/off,
// numbers, quoted strings, words and lists are errors naming the file and the key, never a silent false.
TEST(Scenario, BooleanKeysAreTrueOrFalseAndAnythingElseIsAnErrorNamingTheKey) {
  const std::string s = scenarioText();
  const std::string table = "table: {top_center";
  auto withTable = [&](const std::string& v) { return replaced(s, table, "table: {enabled: " + v + ", top_center"); };
  EXPECT_FALSE(sim::loadScenario(writeScenario("table_false.yaml", withTable("false"))).scene.table.enabled);
  EXPECT_TRUE(sim::loadScenario(writeScenario("table_true.yaml", withTable("true"))).scene.table.enabled);
  EXPECT_FALSE(sim::loadScenario(writeScenario("table_FALSE.yaml", withTable("FALSE"))).scene.table.enabled);
  EXPECT_TRUE(sim::loadScenario(writeScenario("table_True.yaml", withTable("True"))).scene.table.enabled);
  expectScenarioError("table_yes.yaml", withTable("yes"), {"scene.table.enabled", "true or false", "'yes'"});
  expectScenarioError("table_1.yaml", withTable("1"), {"scene.table.enabled", "true or false", "'1'"});
  expectScenarioError("table_maybe.yaml", withTable("maybe"), {"scene.table.enabled", "true or false", "'maybe'"});
  expectScenarioError("table_quoted.yaml", withTable("'true'"), {"scene.table.enabled", "the string 'true'"});
  expectScenarioError("table_list.yaml", withTable("[true]"), {"scene.table.enabled", "true or false"});
  expectScenarioError("table_empty.yaml", withTable("~"), {"scene.table.enabled", "true or false"});
  // The same rule for every boolean key, through --set edits as well.
  const std::string file = test::sourcePath("scenarios/sitting.yaml");
  for (const char* key : {"scene.ground", "scene.table.enabled", "controller.stabilizer", "controller.friction_compensation"}) {
    for (const char* bad : {"yes", "no", "on", "off", "y", "0", "1", "maybe", "'false'"}) {
      try {
        sim::loadScenario(file, {std::string(key) + "=" + bad});
        ADD_FAILURE() << key << "=" << bad << " loaded";
      } catch (const ConfigError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("sitting.yaml"), std::string::npos) << msg;
        EXPECT_NE(msg.find(std::string(key) + ": must be true or false"), std::string::npos) << msg;
      }
    }
    for (const bool v : {false, true}) {
      const sim::Scenario r = sim::loadScenario(file, {std::string(key) + "=" + (v ? "true" : "false")});
      const bool got = std::string(key) == "scene.ground"          ? r.scene.ground
                       : std::string(key) == "scene.table.enabled" ? r.scene.table.enabled
                       : std::string(key) == "controller.stabilizer" ? r.controller.stabilizer
                                                                     : r.controller.frictionCompensation;
      EXPECT_EQ(got, v) << key;
    }
  }
}

TEST(Scenario, SameSeedGivesIdenticalLogsAndAnotherSeedDifferentNoise) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting.yaml"));
  s.duration = 0.2;
  const std::string base = test::scratchDir("same_seed");
  sim::runScenario(s, base + "/a");
  sim::runScenario(s, base + "/b");
  s.seed = s.cosim.seed = 2;
  sim::runScenario(s, base + "/c");
  const std::string a = test::readAll(base + "/a/log.csv"), b = test::readAll(base + "/b/log.csv"), c = test::readAll(base + "/c/log.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const std::string summary = test::readAll(base + "/a/summary.json");
  for (const char* key : {"\"real_time_factor\"", "\"duration_s\"", "\"fell\": false", "\"rleg_thigh_back\": {\"mean_fz_N\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
}

TEST(Scenario, AFullDiskIsAnErrorNotAShorterLog) {
  // /dev/full opens and refuses every write (ENOSPC). The rows sit in the recorder's buffer until it
  // fills or the run closes the log: close() must report the failure, naming the file.
  const sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting.yaml"));
  const std::shared_ptr<const sim::Robot> robot = sim::Robot::load(s.robot);
  const sim::PreparedRun run = sim::prepareRun(*robot, s);
  sim::Simulation sim(run, sim::MetricsOptions{}, false);
  sim::Recorder recorder(sim, "/dev/full");
  sim.setFrameObserver(&recorder);
  for (int k = 0; k < 40; ++k) sim.step();  // 10 frames: 10 rows buffered
  try {
    recorder.close();
    ADD_FAILURE() << "closing a log on a full disk did not fail";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
  sim.setFrameObserver(nullptr);
}

namespace {
void expectSitsTenSeconds(const std::string& robot, const std::string& out) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting.yaml"));
  s.robot = robot;
  const sim::RunSummary r = sim::runScenario(s, out);
  EXPECT_DOUBLE_EQ(r.duration, 10.0);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.faults, 0u);
  EXPECT_EQ(r.framesRejected, 0);
  double thighs = 0.0;
  for (const auto& [name, fz] : r.meanFz)
    if (name.find("thigh_back") != std::string::npos) thighs += fz;
  EXPECT_GT(thighs, 100.0);  // sitting on the backs of the thighs
  ::testing::Test::RecordProperty("real_time_factor", std::to_string(r.realTimeFactor));
}
}  // namespace

TEST(Scenario, DmcJaxonSitsForTenSeconds) {
  expectSitsTenSeconds(test::dmcJaxonSide(), test::scratchDir("sit_dmc_jaxon"));
}

TEST(Scenario, SharedJaxonSitsForTenSeconds) {
  DMC_REQUIRE_JAXON();
  expectSitsTenSeconds(test::jaxonSide(), test::scratchDir("sit_jaxon"));
}

namespace {
sim::RunSummary runTorqueScenario(const std::string& file, const std::string& out) {
  const sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/" + file));
  EXPECT_EQ(s.controller.mode, DMC_FW_MODE_CURRENT_TORQUE);
  const sim::RunSummary r = sim::runScenario(s, test::scratchDir(out));
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.faults, 0u);
  EXPECT_EQ(r.framesRejected, 0);
  // The whole-body layer ran every period and nothing in it was refused, held or replaced.
  EXPECT_EQ(r.online.periods, std::lround(r.duration * s.cosim.tickRate / s.cosim.ticksPerFrame));
  for (const auto& [name, count] : r.online.mustBeZero()) EXPECT_EQ(count, 0) << name;
  return r;
}
double bodyWeight() {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  return m.totalMass() * 9.80665;
}
}  // namespace

// Issue 15: the third-party robots under torque control (the feet hang free).
namespace {
/// The robot's entry in tools/experiments/robots.yaml (what the main job runs it with); null when none.
YAML::Node robotsYamlEntry(const std::string& robot) {
  for (const YAML::Node& r : YAML::LoadFile(test::sourcePath("tools/experiments/robots.yaml"))["robots"])
    if (r["name"].as<std::string>() == robot) return r;
  return YAML::Node();
}

/// The contacts robots.yaml has the main job plan for this robot's torque-controlled runs (its
/// `contacts`), else the scenario's own: the test runs what the main job runs.
std::vector<std::string> plannedContacts(const std::string& robot, const sim::Scenario& s) {
  const YAML::Node r = robotsYamlEntry(robot);
  return r && r["contacts"] ? r["contacts"].as<std::vector<std::string>>() : s.controller.contacts;
}

/// The planned contacts' mean true normal forces sum to the weight within 2 %, and no other contact
/// carries more than 1 % of it (the sum over every contact is the weight for any robot at rest).
void expectThePlannedContactsCarryTheWeight(const sim::RunSummary& r, const std::vector<std::string>& planned,
                                            double weight) {
  double sum = 0.0;
  for (const auto& [contact, fz] : r.meanFz) {
    if (std::find(planned.begin(), planned.end(), contact) != planned.end()) {
      sum += fz;
    } else {
      EXPECT_LT(std::abs(fz), 0.01 * weight) << "unplanned contact " << contact << " carries load";
    }
  }
  EXPECT_NEAR(sum, weight, 0.02 * weight);
  ::testing::Test::RecordProperty("planned_contact_fz_sum_N", std::to_string(sum));
}

// A third-party robot sitting under torque control (sitting_torque.yaml with its side file and the contacts
// robots.yaml plans for it): no fall, no fault, no rejected frame; the planned contacts carry its weight
// and the thighs' estimate is within issue 5's static bound (5 % of the weight).
void expectSitsOnItsWeightUnderTorqueControl(const std::string& robot, const std::string& side, const std::string& name) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"));
  s.robot = side;
  s.controller.contacts = plannedContacts(robot, s);
  const sim::RunSummary r = sim::runScenario(s, test::scratchDir(name));
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.faults, 0u);
  EXPECT_EQ(r.framesRejected, 0);
  const double weight = urdf::loadRobot(side).totalMass() * 9.80665;
  expectThePlannedContactsCarryTheWeight(r, s.controller.contacts, weight);
  EXPECT_LT(r.estimationThighFzRms, 0.05 * weight);
  ::testing::Test::RecordProperty("thigh_fz_rms_N", std::to_string(r.estimationThighFzRms));
}
}  // namespace

TEST(Scenario, SharedJaxonSitsUnderTorqueControlOnItsWeight) {
  DMC_REQUIRE_JAXON();
  expectSitsOnItsWeightUnderTorqueControl("jaxon_jvrc", test::jaxonSide(), "sit_torque_jaxon");
}

// TALOS's arms hold about 170 N each in this posture: its palms' max_normal_force (80 N) keeps the
// distribution within that; without it the shoulders trip on overcurrent at touchdown.
TEST(Scenario, TalosSitsUnderTorqueControlOnItsWeight) {
  DMC_REQUIRE_TALOS();
  expectSitsOnItsWeightUnderTorqueControl("talos", test::talosSide(), "sit_torque_talos");
}

// TALOS's own scene for experiment C (tools/experiments/robots.yaml: its sideways.set edits, read from that
// file so that the test checks the scene the main job runs): the low table, the posture sitting_feet_down.
// Sitting still under torque control on its palms, thighs and both soles, it stands its soles on
// the ground -- each carries at least a sixth of the weight, as the static plan shares it -- and nothing but
// the planned contacts carries it (2 %).
TEST(Scenario, TalosFeetDownSceneStandsItsSolesOnTheGround) {
  DMC_REQUIRE_TALOS();
  std::vector<std::string> edits;
  if (const YAML::Node talos = robotsYamlEntry("talos"))
    for (const YAML::Node& e : talos["sideways"]["set"]) edits.push_back(e.as<std::string>());
  ASSERT_FALSE(edits.empty()) << "robots.yaml gives TALOS no scene for C";
  edits.push_back("controller.contacts=[rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, rleg_sole, lleg_sole]");
  edits.push_back("duration=3.0");
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"), edits);
  s.robot = test::talosSide();
  const sim::RunSummary r = sim::runScenario(s, test::scratchDir("talos_feet_down"));
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.faults, 0u);
  const double weight = urdf::loadRobot(test::talosSide()).totalMass() * 9.80665;
  expectThePlannedContactsCarryTheWeight(r, s.controller.contacts, weight);
  for (const char* sole : {"rleg_sole", "lleg_sole"}) {
    const auto it = std::find_if(r.meanFz.begin(), r.meanFz.end(), [&](const auto& c) { return c.first == sole; });
    ASSERT_NE(it, r.meanFz.end()) << sole;
    EXPECT_GT(it->second, weight / 6) << sole << " does not stand on the ground";
  }
}

// The touchdown of TALOS's palms kicks its light wrists. The multi-rate coupling used to read each
// encoder as the motion extrapolated from the step's start, so the reading jumped at every step
// boundary by the step's velocity change times h: more than the firmware's encoder-jump limit on the
// wrist, which latched an encoder fault at about 30 ms on seeds 1 and 5 (1 and 2 runs of 10 faulted,
// depending on rounding). With the gap blended out over the step, no touchdown trips it.
TEST(Scenario, TalosWristsTouchDownWithoutAnEncoderJump) {
  DMC_REQUIRE_TALOS();
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"));
  s.robot = test::talosSide();
  s.duration = 0.15;
  for (std::uint64_t seed : {1u, 5u}) {
    s.seed = seed;
    const sim::RunSummary r = sim::runScenario(s, sim::RunOptions{});
    EXPECT_EQ(r.faults, 0u) << "seed " << seed;
    for (const auto& [joint, f] : r.faultedJoints) ADD_FAILURE() << joint << " fault " << f << " seed " << seed;
  }
}

// Issue 5 acceptance in co-simulation: CURRENT_TORQUE joints + OnlineSystem hold the sitting posture for
// 10 s; the estimated thigh normal forces are within 5 % of the body weight (RMS) of the truth while static
// and within 10 % from the first push on.
TEST(Scenario, TorqueControlledSittingHoldsAndEstimatesTheThighs) {
  const sim::RunSummary r = runTorqueScenario("sitting_torque.yaml", "sit_torque");
  EXPECT_DOUBLE_EQ(r.duration, 10.0);
  EXPECT_LT(r.estimationThighFzRms, 0.05 * bodyWeight());
  EXPECT_LT(r.zmpTrackingRms, 0.02);
  RecordProperty("thigh_fz_rms_N", std::to_string(r.estimationThighFzRms));
  RecordProperty("zmp_tracking_rms_m", std::to_string(r.zmpTrackingRms));
}

TEST(Scenario, TorqueControlledSittingSurvivesPushesAndKeepsEstimating) {
  const sim::RunSummary r = runTorqueScenario("sitting_push.yaml", "sit_push");
  EXPECT_LT(r.estimationThighFzRms, 0.10 * bodyWeight());
  EXPECT_LT(r.zmpTrackingRms, 0.02);  // the measured ZMP follows the modified one through the pushes
  RecordProperty("thigh_fz_rms_N", std::to_string(r.estimationThighFzRms));
  RecordProperty("zmp_tracking_rms_m", std::to_string(r.zmpTrackingRms));
}

// The compliance baseline drives the sensed hands' forces to the plan's, where plain position control
// leaves whatever the posture's stiffness gives.
TEST(Scenario, ComplianceControlBringsTheHandForcesToThePlan) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting.yaml"));
  s.duration = 3.0;
  const Model m = urdf::loadRobot(s.robot);
  const PlanSample plan = staticPlan(m, sim::sittingConfiguration(m, s.scene.table), s.controller.contacts);
  auto palmError = [&](const sim::RunSummary& r) {
    double e = 0;
    for (const auto& [name, fz] : r.meanFz)
      if (name.find("palm") != std::string::npos) test::keepWorst(e, std::abs(fz - plan.contacts[m.contactId(name)].wrench[2]));
    return e;
  };
  const sim::RunSummary stiff = sim::runScenario(s, test::scratchDir("hands_position"));
  s.controller.compliance = true;
  const sim::RunSummary comp = sim::runScenario(s, test::scratchDir("hands_compliance"));
  EXPECT_FALSE(comp.fell);
  EXPECT_LT(palmError(comp), 0.5 * palmError(stiff));
  RecordProperty("palm_fz_error_position_N", std::to_string(palmError(stiff)));
  RecordProperty("palm_fz_error_compliance_N", std::to_string(palmError(comp)));
}

TEST(Scenario, AnUnknownPlannedContactIsAnErrorNamingTheKey) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"));
  s.controller.contacts.push_back("tail");
  try {
    sim::runScenario(s, test::scratchDir("bad_contact"));
    ADD_FAILURE() << "ran";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("sitting_torque.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("controller.contacts[4]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("tail"), std::string::npos) << msg;
  }
}

// --- Experiment B's pieces: --set edits, initial joints, sensor planes, aimed pendulums --------------------

TEST(Scenario, SetEditsTheFileBeforeItIsReadAndBadEditsNameThemselves) {
  const std::string impact = test::sourcePath("scenarios/impact.yaml");
  const sim::Scenario s = sim::loadScenario(
      impact, {"bodies.0.release_angle=0.25", "controller.friction_compensation=true", "controller.mode=compliance",
               "actuators.coulomb_friction=3"});
  ASSERT_EQ(s.scene.pendulums.size(), 1u);
  EXPECT_DOUBLE_EQ(s.scene.pendulums[0].releaseAngle, 0.25);
  EXPECT_TRUE(s.controller.frictionCompensation);
  EXPECT_TRUE(s.controller.compliance);
  EXPECT_DOUBLE_EQ(s.cosim.coulombFriction, 3.0);
  const sim::Scenario plain = sim::loadScenario(impact);
  EXPECT_DOUBLE_EQ(plain.scene.pendulums[0].releaseAngle, 0.6);  // the file itself is untouched
  EXPECT_FALSE(plain.controller.frictionCompensation);
  auto expectError = [&](const std::string& edit, const std::vector<std::string>& parts) { expectEditError(impact, edit, parts); };
  expectError("bodies.3.mass=1", {"--set bodies.3.mass=1", "not an item", "has 1"});
  expectError("controller.mode.x=1", {"below a plain value"});
  expectError("duration", {"KEY.PATH=VALUE"});
  for (const char* edit : {"controller..mode=torque", ".duration=1", "duration.=1"})
    expectError(edit, {std::string("--set ") + edit, "empty key"});
  expectError("duration=-2", {"impact.yaml", "duration", "> 0"});       // then read like the file
  expectError("controller.colour=red", {"controller.colour", "unknown key"});
  expectError("bodies.0.material.stiffness=[1", {"not YAML"});
}

// controller.estimator reaches dmc::ContactWrenchEstimatorConfig; a value its check() refuses, or an unknown
// key, is an error naming the file and the key path.
TEST(Scenario, EstimatorWeightsAreReadAndBadOnesNameTheKey) {
  const std::string torque = test::sourcePath("scenarios/sitting_torque.yaml");
  const sim::Scenario s = sim::loadScenario(torque, {"controller.estimator.joint_weight=0.2", "controller.estimator.coriolis=true",
                                                     "controller.estimator.plan_prior=false",
                                                     "controller.estimator.gyro_derivative_stages=1",
                                                     "controller.estimator.gyro_derivative_cutoff_hz=15"});
  EXPECT_DOUBLE_EQ(s.controller.estimator.jointWeight, 0.2);
  EXPECT_EQ(s.controller.gyroDerivativeStages, 1);
  EXPECT_DOUBLE_EQ(s.controller.gyroDerivativeCutoffHz, 15.0);
  EXPECT_TRUE(s.controller.estimator.coriolis);
  EXPECT_FALSE(s.controller.estimatorPlanPrior);
  EXPECT_DOUBLE_EQ(s.controller.estimator.rootForceWeight, ContactWrenchEstimatorConfig{}.rootForceWeight);
  const sim::Scenario plain = sim::loadScenario(torque);
  EXPECT_TRUE(plain.controller.estimatorPlanPrior);
  EXPECT_EQ(plain.controller.gyroDerivativeStages, OnlineSystemConfig{}.gyroDerivativeStages);
  EXPECT_DOUBLE_EQ(plain.controller.gyroDerivativeCutoffHz, OnlineSystemConfig{}.gyroDerivativeCutoffHz);
  EXPECT_DOUBLE_EQ(plain.controller.estimator.jointWeight, ContactWrenchEstimatorConfig{}.jointWeight);
  auto expectError = [&](const std::string& edit, const std::vector<std::string>& parts) { expectEditError(torque, edit, parts); };
  expectError("controller.estimator.joint_weight=-1", {"sitting_torque.yaml", "controller.estimator", "jointWeight"});
  expectError("controller.estimator.force_regularization=0", {"controller.estimator", "forceRegularization"});
  expectError("controller.estimator.gain=1", {"controller.estimator.gain", "unknown key"});
  expectError("controller.estimator.coriolis=1", {"controller.estimator.coriolis", "true or false"});
  expectError("controller.estimator.gyro_derivative_stages=3", {"controller.estimator.gyro_derivative_stages", "1 or 2"});
  expectError("controller.estimator.gyro_derivative_cutoff_hz=0", {"controller.estimator.gyro_derivative_cutoff_hz", "> 0 Hz"});
}

// controller.contact_detection reaches dmc::ContactDetectionConfig, checked the same way.
TEST(Scenario, ContactDetectionSettingsAreReadAndBadOnesNameTheKey) {
  const std::string sideways = test::sourcePath("scenarios/sitting_sideways.yaml");
  expectEditError(sideways, "controller.contact_detection.off_force_N=50", {"sitting_sideways.yaml", "controller.contact_detection", "offForce"});
  expectEditError(sideways, "controller.contact_detection.on_force_N=-1", {"controller.contact_detection", "onForce"});
  expectEditError(sideways, "controller.contact_detection.on_samples=0", {"controller.contact_detection.on_samples"});
  expectEditError(sideways, "controller.contact_detection.latency=1", {"controller.contact_detection.latency", "unknown key"});
  expectEditError(sideways, "controller.contact_detection.max_gap_m=-0.01", {"controller.contact_detection", "maxGap"});
  const sim::Scenario s = sim::loadScenario(sideways, {"controller.contact_detection.enabled=true",
                                                       "controller.contact_detection.on_samples=4"});
  EXPECT_TRUE(s.controller.detection.enabled);
  EXPECT_EQ(s.controller.detection.onSamples, 4);
  EXPECT_FALSE(sim::loadScenario(sideways).controller.detection.enabled);
}

// controller.com_offset reaches dmc::ComOffsetConfig (the model-error estimate): the library's default when
// absent, read, written out resolved, and a bad value names the key and the rule.
TEST(Scenario, ComOffsetSettingsAreReadWrittenAndBadOnesNameTheKey) {
  const std::string torque = test::sourcePath("scenarios/sitting_torque.yaml");
  EXPECT_EQ(sim::loadScenario(torque).controller.comOffset.rate, ComOffsetConfig{}.rate);
  const sim::Scenario s = sim::loadScenario(torque, {"controller.com_offset.rate_per_s=2", "controller.com_offset.max_m=0.01"});
  EXPECT_DOUBLE_EQ(s.controller.comOffset.rate, 2.0);
  EXPECT_DOUBLE_EQ(s.controller.comOffset.max, 0.01);
  EXPECT_NE(sim::resolvedScenarioYaml(s).find("com_offset: {rate_per_s: 2, max_m: 0.01}"), std::string::npos);
  expectEditError(torque, "controller.com_offset.rate_per_s=-1", {"sitting_torque.yaml", "controller.com_offset", "rate"});
  expectEditError(torque, "controller.com_offset.gain=1", {"controller.com_offset.gain", "unknown key"});
}

// controller.cycle_feedback_odometry: which pelvis the cycle feedback measures; written out resolved.
TEST(Scenario, CycleFeedbackOdometryIsReadWrittenAndABadValueNamesTheKey) {
  const std::string sideways = test::sourcePath("scenarios/sitting_sideways.yaml");
  EXPECT_TRUE(sim::loadScenario(sideways).controller.cycleFeedbackOdometry);
  const sim::Scenario s = sim::loadScenario(sideways, {"controller.cycle_feedback_odometry=false"});
  EXPECT_FALSE(s.controller.cycleFeedbackOdometry);
  EXPECT_NE(sim::resolvedScenarioYaml(s).find("cycle_feedback_odometry: false"), std::string::npos);
  expectEditError(sideways, "controller.cycle_feedback_odometry=2", {"controller.cycle_feedback_odometry", "true or false"});
}

TEST(Scenario, ImpactSettingsAreCheckedAgainstTheRobotNamingTheKey) {
  const std::string text = test::readAll(test::sourcePath("scenarios/impact.yaml"));
  auto runError = [&](const std::string& name, const std::string& edited, const std::vector<std::string>& parts) {
    const std::string p = writeScenario(name, edited);
    try {
      sim::Scenario s = sim::loadScenario(p);
      s.duration = 0.01;
      sim::runScenario(s, test::scratchDir(name));
      ADD_FAILURE() << name << " ran";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  runError("no_joint.yaml", replaced(text, "LARM_JOINT7: -1.4", "LARM_JOINT9: -1.4"), {"initial_joints.LARM_JOINT9"});
  runError("joint_range.yaml", replaced(text, "LARM_JOINT4: 0.0", "LARM_JOINT4: 1.5"), {"initial_joints.LARM_JOINT4", "range"});
  runError("no_sensor_plane.yaml", replaced(text, "sensor_planes: [{sensor: lhsensor", "sensor_planes: [{sensor: lhand"),
           {"scene.sensor_planes[0].sensor", "lhand"});
  runError("no_aim.yaml", replaced(text, "aim: lhsensor", "aim: lfsensorx"), {"bodies[0].aim", "lfsensorx"});
  // The posture comes from the robot's side file: a name it does not define is the scenario's mistake.
  runError("no_posture.yaml", replaced(text, "initial_posture: sitting", "initial_posture: kneeling"),
           {"initial_posture", "kneeling", "postures"});
  // The arm left on the table: the sensor plane faces down, no pendulum can strike it at its lowest point.
  runError("plane_down.yaml", replaced(text, "LARM_JOINT1: 0.0, LARM_JOINT2: 1.5708, LARM_JOINT4: 0.0, LARM_JOINT7: -1.4,", ""),
           {"bodies[0].aim", "horizontal"});
  runError("not_sensed.yaml", replaced(text, "free_contacts: [larm_palm]", "free_contacts: [lleg_thigh_back]"),
           {"controller.free_contacts[0]", "no force sensor"});
  expectScenarioError("aim_and_pivot.yaml", replaced(text, "aim: lhsensor", "aim: lhsensor, pivot: [0, 0, 2]"), {"bodies[0]", "exactly one of"});
}

namespace {
/// The impact log's F/T reading against the true contact wrench of the palm it senses, moved into the
/// sensor's frame (moments about its origin) with dmc's kinematics at each row's logged state. Before the
/// release, the plane (a 1 m sphere reaching through the table and the robot) carries nothing -- it touches
/// only the weight; at the strike the sensor must read the plane's whole contact wrench. The log's 9
/// significant digits (states and wrenches) bound the agreement: 1e-6 of the peak (0.3 mN, N m) is far
/// above that rounding (1.3e-6 N, 2.7e-7 N m measured) and far below a misplaced reading (moving the lever
/// arm by 1 mm gives 0.29 N m).
void expectSensorReadsThePalmsContact(const Model& m, const std::string& log) {
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) head.push_back(line);
  std::vector<std::size_t> looked;
  auto col = [&](const std::string& c) {
    looked.push_back(static_cast<std::size_t>(std::find(head.begin(), head.end(), c) - head.begin()));
    EXPECT_LT(looked.back(), head.size()) << log << ": no column " << c;
    return looked.back();
  };
  const std::size_t t = col("t_s");
  std::size_t sensor[6], palm[6], root[7];
  const char* axes[6] = {"fx", "fy", "fz", "nx", "ny", "nz"};
  for (int i = 0; i < 6; ++i) {
    const std::string unit = i < 3 ? "_true_N" : "_true_Nm";
    sensor[i] = col(std::string("lhsensor_") + axes[i] + unit);
    palm[i] = col(std::string("larm_palm_") + axes[i] + unit);
  }
  for (int i = 0; i < 7; ++i) root[i] = col(i < 3 ? std::string("root_") + "xyz"[i] + "_m" : std::string("root_q") + "xyzw"[i - 3]);
  std::vector<std::pair<Index, std::size_t>> joints;  // q index, column
  for (Index b = 1; b < m.nbodies; ++b)
    if (m.jointNv[b] == 1) joints.emplace_back(m.idxQ[b], col(m.jointNames[b] + "_q_true_rad"));
  for (std::size_t c : looked) ASSERT_LT(c, head.size());
  const Index sensorFrame = m.forceSensors[m.forceSensorId("lhsensor")].frame;
  const Index palmFrame = m.contacts[m.contactId("larm_palm")].frame;
  Data d(m);
  VecX q = neutral(m);
  double restMax = 0, strikeMax = 0, forceMismatch = 0, momentMismatch = 0;
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) v.push_back(std::stod(line));
    ASSERT_EQ(v.size(), head.size()) << log << ": row " << rows;
    for (int i = 0; i < 7; ++i) q[i] = v[root[i]];
    for (const auto& [iq, c] : joints) q[iq] = v[c];
    forwardKinematics(m, d, q);
    updateFramePlacements(m, d);
    const SE3& S = d.oMf[sensorFrame];
    const Vec3 f(v[palm[0]], v[palm[1]], v[palm[2]]), n(v[palm[3]], v[palm[4]], v[palm[5]]);
    const Vec3 fs = S.R.transpose() * f, ns = S.R.transpose() * (n + (d.oMf[palmFrame].p - S.p).cross(f));
    const Vec3 readF(v[sensor[0]], v[sensor[1]], v[sensor[2]]), readN(v[sensor[3]], v[sensor[4]], v[sensor[5]]);
    if (v[t] < 1.5) test::keepWorst(restMax, readF.norm());
    test::keepWorst(strikeMax, v[sensor[2]]);
    test::keepWorst(forceMismatch, (readF - fs).norm());
    test::keepWorst(momentMismatch, (readN - ns).norm());
    ++rows;
  }
  EXPECT_GT(rows, 500);
  EXPECT_LT(restMax, 1e-6);
  EXPECT_GT(strikeMax, 200.0);
  EXPECT_LT(forceMismatch, 1e-6 * strikeMax);
  EXPECT_LT(momentMismatch, 1e-6 * strikeMax * 1.0);  // N m: the peak force at a 1 m lever bounds it
  std::printf("impact: sensor vs palm contact, force %.3g N, moment %.3g N m (peak %.1f N)\n", forceMismatch,
              momentMismatch, strikeMax);
}
}  // namespace

TEST(Scenario, AnAimedWeightMeetsTheSensorPlaneAtItsLowestPointAndOnlyThere) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/impact.yaml"), {"controller.mode=compliance"});
  const Model m = urdf::loadRobot(s.robot);
  const VecX q0 = sim::initialConfiguration(m, s);
  const sim::Scenario r = sim::resolvePendulumAims(m, s, q0);
  Data d(m);
  forwardKinematics(m, d, q0);
  updateFramePlacements(m, d);
  const SE3& S = d.oMf[m.forceSensors[m.forceSensorId("lhsensor")].frame];
  const sim::PendulumParams& p = r.scene.pendulums[0];
  const Vec3 n = S.R * Vec3(0, 0, -1);  // the plane's outward normal (level in this posture)
  const Vec3 lowest = p.pivot - Vec3(0, 0, p.length);
  EXPECT_NEAR((lowest - (S.p + p.radius * n)).norm(), 0.0, 1e-3 * p.radius);  // touching at the sensor origin
  EXPECT_NEAR(p.axis.dot(n), 0.0, 1e-12);
  EXPECT_NEAR(p.axis.z(), 0.0, 1e-12);
  // A positive release angle holds the weight on the outward side: it swings into the plane.
  const Vec3 held = Eigen::AngleAxisd(p.releaseAngle, p.axis.normalized()) * Vec3(0, 0, -p.length);
  EXPECT_GT(held.dot(n), 0.3 * p.length);

  s.duration = 2.3;
  // The sensor as Simbody's reaction of a massless plate welded at it: a measurement independent of the
  // contact sums the contact columns come from (the default reading would compare those sums with themselves).
  s.scene.sensorPlates = true;
  const std::string out = test::scratchDir("impact_compliance");
  const sim::RunSummary run = sim::runScenario(s, out);
  EXPECT_FALSE(run.fell);
  expectSensorReadsThePalmsContact(m, out + "/log.csv");
  const std::string summary = test::readAll(out + "/summary.json");
  EXPECT_NE(summary.find("\"lhsensor\": {\"peak_fz_N\""), std::string::npos);
}

// Experiment B's claim at one height, from the same initial state: current-based torque control lowers the
// peak hand force against stiff joints + compliance control, and the firmware's friction compensation
// lowers it further.
TEST(Scenario, TorqueControlAbsorbsTheImpactBetterAndFrictionCompensationMore) {
  auto peak = [](const std::vector<std::string>& edits, const std::string& name) {
    std::vector<std::string> e = edits;
    e.push_back("duration=2.3");
    const sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/impact.yaml"), e);
    const std::string out = test::scratchDir(name);
    EXPECT_FALSE(sim::runScenario(s, out).fell) << name;
    const std::string j = test::readAll(out + "/summary.json");
    const auto at = j.find("\"lhsensor\": {\"peak_fz_N\": ");
    EXPECT_NE(at, std::string::npos);
    return at == std::string::npos ? 0.0 : std::stod(j.substr(at + 26));
  };
  const double compliance = peak({"controller.mode=compliance", "controller.bandwidth_hz=20", "controller.damping_ratio=0.7"},
                                 "impact_c");
  const double torque = peak({}, "impact_t");
  const double fc = peak({"controller.friction_compensation=true"}, "impact_fc");
  EXPECT_LT(torque, 0.90 * compliance);  // 15 % at this height (the paper: 14 %)
  EXPECT_LT(fc, 0.99 * torque);
  RecordProperty("peak_compliance_N", std::to_string(compliance));
  RecordProperty("peak_torque_N", std::to_string(torque));
  RecordProperty("peak_friction_comp_N", std::to_string(fc));
}
