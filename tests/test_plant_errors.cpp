// Plant errors (sim/plant_errors.hpp): zero errors are the nominal run bit for bit; each error changes the
// plant, its sensors or its bus as specified; bad values name the file and the key; a budget's draws are
// seeded, bounded and written out.
#include "sim_test_support.hpp"

#include "cosim.hpp"
#include "online_layer.hpp"
#include "posture.hpp"
#include "posture_hold.hpp"
#include "run.hpp"

#include <dmc/center_of_mass.hpp>
#include <dmc/configuration.hpp>
#include <dmc/crba.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

using namespace dmc;

namespace {

const double kG = 9.80665;

/// The locked sitting robot's mean contact force over its last second of three.
Vec3 sittingContactForce(const sim::PlantErrors& e) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;
  sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4, true, e);
  p.setState(sim::sittingConfiguration(m, scene.table), VecX::Zero(m.nv));
  p.lockJoints(true);
  Vec3 f = Vec3::Zero();
  int n = 0;
  for (int k = 0; k < 6000; ++k) {
    p.advance();
    if (k >= 4000) { f += p.totalContactForce(); ++n; }
  }
  return f / n;
}

/// A 0.3 s torque-controlled sitting run's log.csv rows without the online system's wall-clock timings
/// (the time_* columns: the only ones a rerun changes).
std::vector<std::string> runLog(const std::vector<std::string>& overrides, const std::string& name) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_torque.yaml"), overrides);
  s.duration = 0.3;
  const std::string dir = test::scratchDir(name);
  sim::runScenario(s, dir);
  std::istringstream in(test::readAll(dir + "/log.csv"));
  std::vector<std::string> rows;
  std::vector<bool> timing;
  for (std::string line; std::getline(in, line);) {
    std::istringstream cells(line);
    std::string row, cell;
    for (std::size_t c = 0; std::getline(cells, cell, ','); ++c) {
      if (rows.empty()) timing.push_back(cell.rfind("time_", 0) == 0);  // the header row
      if (c >= timing.size() || !timing[c]) row += cell + ",";
    }
    rows.push_back(row);
  }
  return rows;
}

/// The first row where two logs differ (-1: none).
long firstDifference(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i)
    if (i >= a.size() || i >= b.size() || a[i] != b[i]) return static_cast<long>(i);
  return -1;
}

/// The first actuated joint's angle as its state frame reports it, and as the plant has it.
std::pair<double, double> reportedAndTrue(const sim::Cosim& cs, const Model& m) {
  VecX q, v;
  cs.plant().getState(q, v);
  return {cs.stateFrames()[0].q_q24 / 16777216.0, q[m.idxQ[m.actuated[0]]]};
}

void expectErrorsKey(const std::string& yaml, const std::vector<std::string>& parts) {
  static const std::string dir = test::scratchDir("plant_error_files");
  std::string t = test::readAll(test::sourcePath("scenarios/sitting.yaml"));
  t.replace(t.find("robot: ../robots/"), 17, "robot: " + test::sourcePath("robots/"));
  const std::string p = dir + "/bad.yaml";
  std::ofstream(p) << t << yaml;
  try {
    const sim::Scenario s = sim::loadScenario(p);
    const auto robot = sim::Robot::load(s.robot);
    sim::prepareRun(*robot, s);
    ADD_FAILURE() << yaml << " was accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  }
}

}  // namespace

// Entries that change nothing (scale 1, offsets 0, probabilities 0) are not applied: the log is the nominal
// one to the last digit. A 1 mrad offset on one joint does change it (the comparison can fail).
TEST(PlantErrors, ZeroErrorsGiveTheNominalRunBitForBit) {
  const Model& m = test::dmcJaxon();
  const std::string link = m.bodyNames[1], joint = m.jointNames[m.actuated[0]];
  const std::string sensor = m.forceSensors[0].name, imu = m.imus[0].name;
  const std::vector<std::string> nominal = runLog({}, "pe_nominal");
  ASSERT_GT(nominal.size(), 100u);
  const std::vector<std::string> zero = runLog({"plant_errors.mass_scale=1", "plant_errors.links." + link + ".mass_scale=1",
                                   "plant_errors.joints." + joint + ".zero_offset_rad=0",
                                   "plant_errors.joints." + joint + ".friction_scale=1",
                                   "plant_errors.joints." + joint + ".stiffness_Nm_per_rad=0",
                                   "plant_errors.joint_stiffness_Nm_per_rad=0", "plant_errors.joint_damping_Nms_per_rad=0",
                                   "plant_errors.force_sensors." + sensor + ".gain=1",
                                   "plant_errors.imus." + imu + ".tilt_rad=[0, 0, 0]", "plant_errors.bus.command_loss=0",
                                   "plant_errors.bus.state_loss=0", "plant_errors.drift.ft_force_N_per_sqrt_s=0"},
                                  "pe_zero");
  EXPECT_EQ(firstDifference(zero, nominal), -1);
  // The state itself, to the last bit (the log rounds to 9 digits), under the online system.
  const sim::SceneParams scene;
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  std::vector<VecX> end;
  for (int k = 0; k < 2; ++k) {
    sim::CosimParams c;
    if (k) {
      c.errors.links.push_back({link});
      c.errors.joints.push_back({joint});
      c.errors.forceSensors.push_back({sensor});
      c.errors.imus.push_back({imu});
    }
    sim::Cosim cs(m, test::dmcJaxonUrdf(), scene, c);
    cs.reset(q0, VecX::Zero(m.nv));
    sim::ControllerSettings settings;
    settings.mode = DMC_FW_MODE_CURRENT_TORQUE;
    sim::OnlineLayer wb(m, q0, settings, settings.contacts);
    for (int i = 0; i < 400; ++i) cs.step(wb);
    VecX q, v;
    cs.plant().getState(q, v);
    end.push_back((VecX(q.size() + v.size()) << q, v).finished());
  }
  EXPECT_EQ(std::memcmp(end[0].data(), end[1].data(), sizeof(double) * static_cast<std::size_t>(end[0].size())), 0);
  const auto offset = runLog({"plant_errors.joints." + joint + ".zero_offset_rad=0.001"}, "pe_offset");
  EXPECT_NE(firstDifference(offset, nominal), -1);
}

// A mass scale s makes the plant s times heavier: the sitting contacts carry s times the weight; a payload
// adds its own weight. The armature solve's model is the plant's (its mass and CoM are Simbody's).
TEST(PlantErrors, AMassScaleAndAPayloadChangeTheWeightTheContactsCarry) {
  const Model& m = test::dmcJaxon();
  const double weight = m.totalMass() * kG;
  const Vec3 nominal = sittingContactForce({});
  sim::PlantErrors heavy;
  heavy.massScale = 1.1;
  EXPECT_NEAR(sittingContactForce(heavy).z() / nominal.z(), 1.1, 0.002);
  sim::PlantErrors loaded;
  loaded.payloads.push_back({m.bodyNames[0], 10.0, Vec3(0.05, 0.0, 0.1)});
  EXPECT_NEAR(sittingContactForce(loaded).z() - nominal.z(), 10.0 * kG, 0.002 * weight);
}

TEST(PlantErrors, ThePlantsDynamicsModelIsSimbodysBody) {
  const Model& m = test::dmcJaxon();
  sim::PlantErrors e;
  e.massScale = 0.95;
  for (Index b = 1; b < m.nbodies; b += 3) e.links.push_back({m.bodyNames[b], 1.2, Vec3(0.01, -0.02, 0.03), 1.5});
  e.payloads.push_back({m.bodyNames[2], 3.0, Vec3(0.1, 0.0, 0.0)});
  // Links the plant's tree merges into their bodies (fixed joints, as the loader merges them).
  e.links.push_back({"RARM_HAND", 1.3, Vec3(0.02, 0.01, -0.03), 0.8});
  e.payloads.push_back({"HEAD_CAMERA", 1.5, Vec3(0.05, 0.0, 0.02)});
  for (const bool merged : {true, false}) {  // the default tree, and a welded body for each fixed link
    sim::SceneParams scene;
    scene.mergeFixedLinks = merged;
    sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4, true, e);
    const Model& dyn = p.dynamicsModel();
    ASSERT_NE(&dyn, &m);
    std::mt19937_64 rng(3);
    for (int k = 0; k < 5; ++k) {
      const VecX q = randomConfiguration(m, rng);
      p.setState(q, VecX::Zero(m.nv));
      const SimTK::State& s = p.state();
      p.tree().system.realize(s, SimTK::Stage::Position);
      const double mass = p.tree().matter.calcSystemMass(s);
      const SimTK::Vec3 com = p.tree().matter.calcSystemMassCenterLocationInGround(s);
      Data d(dyn);
      const Vec3 c = centerOfMass(dyn, d, q);
      EXPECT_NEAR(dyn.totalMass(), mass, 1e-12 * mass);
      EXPECT_LT((c - sim::fromSim(com)).norm(), 1e-12);
      // The inertias too: Simbody's mass matrix (its u order, its free-joint axes) against dmc's CRBA, both
      // without the rotors, compared through a StateMap of the plant's tree.
      crba(dyn, d, q);
      EXPECT_LT((test::simbodyMassMatrixInDmc(p, dyn, q) - d.M).norm(), 1e-10 * d.M.norm());
    }
    EXPECT_NE(dyn.totalMass(), m.totalMass());
  }
}

namespace {
/// The value of attribute `name` of the first `<tag ...>` element in `block` ("" when there is none).
std::string attribute(const std::string& block, const std::string& tag, const std::string& name) {
  const std::size_t t = block.find("<" + tag + " ");
  if (t == std::string::npos) return "";
  const std::size_t close = block.find('>', t), at = block.find(" " + name + "=\"", t);
  if (at == std::string::npos || at > close) return "";
  const std::size_t v = at + name.size() + 3;
  return block.substr(v, block.find('"', v) - v);
}

/// Every <link>'s <inertial> of a URDF whose inertial origins have no rotation (dmc_jaxon's), read with a
/// plain text scan (not std::regex: GCC 12 warns inside it under the sanitizers, and -Werror stops the
/// build): an independent reading of the nominal mass properties, not the loader's or Simbody's.
std::map<std::string, Inertia> urdfInertials(const std::string& path) {
  const std::string text = test::readAll(path);
  std::map<std::string, Inertia> out;
  const std::string open = "<link name=\"";
  for (std::size_t p = text.find(open); p != std::string::npos;) {
    const std::size_t next = text.find(open, p + 1), n = p + open.size();
    const std::string name = text.substr(n, text.find('"', n) - n);
    const std::size_t i0 = text.find("<inertial>", p);
    if (i0 != std::string::npos && i0 < next) {  // this link's own inertial
      const std::string block = text.substr(i0, text.find("</inertial>", i0) - i0);
      EXPECT_EQ(attribute(block, "origin", "rpy"), "0 0 0") << name;  // the closed form assumes CoM axes
      std::istringstream xyz(attribute(block, "origin", "xyz"));
      Vec3 c;
      xyz >> c.x() >> c.y() >> c.z();
      auto v = [&](const char* a) { return std::stod(attribute(block, "inertia", a)); };
      Mat3 I;
      I << v("ixx"), v("ixy"), v("ixz"), v("ixy"), v("iyy"), v("iyz"), v("ixz"), v("iyz"), v("izz");
      out[name] = Inertia(std::stod(attribute(block, "mass", "value")), c, I);
    }
    p = next;
  }
  return out;
}
}  // namespace

// The plant's edited mass properties against their closed form from the URDF's nominal inertials and the
// error spec (mass m' = s_global s_link m, CoM c + offset, I' = s_global s_link s_inertia I about the CoM, a
// payload a point mass): the total mass and the CoM of both the dynamics model and Simbody's tree, each
// body's inertia of the model, and Simbody's mass matrix against the CRBA of the closed-form model.
TEST(PlantErrors, TheEditedMassPropertiesAreTheClosedFormOfTheUrdfAndTheSpec) {
  const Model& m = test::dmcJaxon();
  const std::map<std::string, Inertia> nominal = urdfInertials(test::dmcJaxonUrdf());
  ASSERT_EQ(nominal.size(), 37u);  // every link of dmc_jaxon.urdf has an inertial
  const double global = 0.95;
  std::map<std::string, Vec3> scales;  // per edited link: its mass scale, its inertia scale, 0
  std::map<std::string, Vec3> offsets;
  sim::PlantErrors e;
  e.massScale = global;
  for (const std::string& l : {m.bodyNames[1], m.bodyNames[4], std::string("RARM_HAND")}) {
    e.links.push_back({l, 1.2, Vec3(0.01, -0.02, 0.03), 1.5});
    scales[l] = Vec3(1.2, 1.5, 0);
    offsets[l] = Vec3(0.01, -0.02, 0.03);
  }
  e.payloads.push_back({m.bodyNames[2], 3.0, Vec3(0.1, 0.0, 0.0)});
  e.payloads.push_back({"HEAD_CAMERA", 1.5, Vec3(0.05, 0.0, 0.02)});
  // The closed form, link by link, in each link's frame.
  std::map<std::string, Inertia> edited;
  double total = 0;
  for (const auto& [name, in] : nominal) {
    const Vec3 k = scales.count(name) ? scales[name] : Vec3(1, 1, 0);
    const Vec3 off = offsets.count(name) ? offsets[name] : Vec3::Zero();
    edited[name] = Inertia(global * k[0] * in.mass, in.com + off, global * k[0] * k[1] * in.Ic);
    total += edited[name].mass;
  }
  for (const auto& pl : e.payloads) {
    edited[pl.link] = edited[pl.link] + Inertia(pl.mass, pl.point, Mat3::Zero());
    total += pl.mass;
  }
  // Per body: its links' edited inertias moved into the body frame.
  Model expected = m;
  for (Index b = 0; b < m.nbodies; ++b) expected.inertia[b] = Inertia::Zero();
  int links = 0;
  for (const Frame& f : m.frames)
    if (f.type == FrameType::Link && edited.count(f.name)) {
      expected.inertia[f.body] = expected.inertia[f.body] + edited[f.name].transformed(f.placement);
      ++links;
    }
  ASSERT_EQ(links, 37) << "a URDF link without its frame in the model";
  EXPECT_NEAR(expected.totalMass(), total, 1e-12 * total);
  sim::Plant p(m, test::dmcJaxonUrdf(), sim::SceneParams{}, 5e-4, true, e);
  const Model& dyn = p.dynamicsModel();
  EXPECT_NEAR(dyn.totalMass(), total, 1e-12 * total);
  for (Index b = 0; b < m.nbodies; ++b) {
    const Inertia& a = dyn.inertia[b], &x = expected.inertia[b];
    EXPECT_NEAR(a.mass, x.mass, 1e-12 * total) << m.bodyNames[b];
    EXPECT_LT((a.com - x.com).norm(), 1e-12) << m.bodyNames[b];
    EXPECT_LT((a.Ic - x.Ic).norm(), 1e-12 * (1 + x.Ic.norm())) << m.bodyNames[b];
  }
  std::mt19937_64 rng(5);
  for (int k = 0; k < 3; ++k) {
    const VecX q = randomConfiguration(m, rng);
    p.setState(q, VecX::Zero(m.nv));
    p.tree().system.realize(p.state(), SimTK::Stage::Position);
    Data d(m);
    forwardKinematics(m, d, q);
    updateFramePlacements(m, d);
    Vec3 com = Vec3::Zero();  // the closed form: the links' CoMs placed by dmc's kinematics
    for (std::size_t i = 0; i < m.frames.size(); ++i) {
      const Frame& f = m.frames[i];
      if (f.type == FrameType::Link && edited.count(f.name))
        com += edited[f.name].mass * d.oMf[static_cast<Index>(i)].act(edited[f.name].com) / total;
    }
    Data dd(dyn);
    EXPECT_LT((centerOfMass(dyn, dd, q) - com).norm(), 1e-12);
    EXPECT_NEAR(p.tree().matter.calcSystemMass(p.state()), total, 1e-12 * total);
    EXPECT_LT((sim::fromSim(p.tree().matter.calcSystemMassCenterLocationInGround(p.state())) - com).norm(), 1e-12);
    crba(expected, dd, q);
    EXPECT_LT((test::simbodyMassMatrixInDmc(p, expected, q) - dd.M).norm(), 1e-10 * dd.M.norm());
  }
}

// The encoder (and the firmware's start-up angle) reads link angle + offset; POSITION mode then holds the
// reading at the target, so the link ends the offset away from where the nominal plant holds it.
TEST(PlantErrors, AJointZeroOffsetMakesTheEncoderReadBesideTheLink) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  double held[2];
  for (int k = 0; k < 2; ++k) {
    sim::CosimParams c;
    const double offset = k ? 0.02 : 0.0;
    if (k) c.errors.joints.push_back({m.jointNames[m.actuated[0]], offset, 1.0});
    sim::Cosim cs(m, test::dmcJaxonUrdf(), scene, c);
    cs.reset(q0, VecX::Zero(m.nv));
    sim::PostureHold wb(m, q0, sim::ControllerSettings{});
    cs.step(wb);
    const auto [reported, truth] = reportedAndTrue(cs, m);
    EXPECT_NEAR(reported - truth, offset, 1e-4);
    while (cs.time() < 1.0) cs.step(wb);
    held[k] = reportedAndTrue(cs, m).second;
  }
  EXPECT_NEAR(held[1] - held[0], -0.02, 0.002);
}

// A joint spring (a harmonic drive's flexspline) puts the rotor, and the encoder on it, tau / k away from
// the link; a rigid joint's encoder reads its link. A spring too stiff for its link's inertia at the
// mechanical step is refused, naming the joint and the stiffness it could hold.
TEST(PlantErrors, AJointSpringMakesTheEncoderReadTauOverKFromTheLink) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  const double k = 2e4;
  sim::CosimParams c;
  for (const char* j : {"RLEG_JOINT2", "RLEG_JOINT3", "LLEG_JOINT2", "LLEG_JOINT3", "CHEST_JOINT1"})
    c.errors.joints.push_back({j, 0.0, 1.0, k, 20.0});
  sim::Cosim cs(m, test::dmcJaxonUrdf(), scene, c);
  cs.reset(q0, VecX::Zero(m.nv));
  sim::PostureHold wb(m, q0, sim::ControllerSettings{});
  while (cs.time() < 1.5) cs.step(wb);
  VecX q, v;
  cs.plant().getState(q, v);
  double largest = 0.0;
  for (std::size_t j = 0; j < cs.jointBodies().size(); ++j) {
    const Index b = cs.jointBodies()[j];
    const double deflection = cs.encoderAngle(j) - q[m.idxQ[b]], tau = cs.appliedTorques()[static_cast<Eigen::Index>(j)];
    if (c.errors.jointError(m.jointNames[b]).elastic()) {
      EXPECT_NEAR(deflection, tau / k, 0.03 * std::abs(tau / k) + 2e-6) << m.jointNames[b];
      largest = std::max(largest, std::abs(tau / k));
    } else {
      EXPECT_LT(std::abs(deflection), 2e-5) << m.jointNames[b];  // the blended link reading
    }
  }
  EXPECT_GT(largest, 3e-4);  // the springs carry load: a deflection the encoders resolve 60 times over
  sim::CosimParams stiff;
  stiff.errors.jointStiffness = k;  // every joint, the ankles' and wrists' too
  try {
    sim::Cosim bad(m, test::dmcJaxonUrdf(), scene, stiff);
    bad.reset(q0, VecX::Zero(m.nv));
    ADD_FAILURE() << "a 2e4 N m/rad spring on every joint was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mechanical step holds at most"), std::string::npos) << e.what();
  }
}

TEST(PlantErrors, AFrictionScaleScalesTheGearFriction) {
  const Model& m = test::dmcJaxon();
  sim::CosimParams c;
  c.errors.frictionScale = 2.0;
  c.errors.joints.push_back({m.jointNames[m.actuated[1]], 0.0, 1.5});
  sim::Cosim cs(m, test::dmcJaxonUrdf(), sim::SceneParams{}, c);
  const sim::Actuator& a0 = cs.actuators()[0];
  const sim::Actuator& a1 = cs.actuators()[1];
  EXPECT_DOUBLE_EQ(a0.frictionTorque(0.5), 2.0 * (c.coulombFriction * std::tanh(0.5 / 0.02) + c.viscousFriction * 0.5));
  EXPECT_DOUBLE_EQ(a1.frictionTorque(0.5), 3.0 * (c.coulombFriction * std::tanh(0.5 / 0.02) + c.viscousFriction * 0.5));
}

// The real table 1 cm higher than believed: the robot, placed for the believed table, comes to rest 1 cm up.
TEST(PlantErrors, ATableOffsetMovesTheRealTable) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  double z[2];
  for (int k = 0; k < 2; ++k) {
    sim::PlantErrors e;
    if (k) e.tableOffset = Vec3(0.0, 0.0, 0.01);
    sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4, true, e);
    p.setState(q0, VecX::Zero(m.nv));
    p.lockJoints(true);
    for (int i = 0; i < 4000; ++i) p.advance();
    VecX q, v;
    p.getState(q, v);
    z[k] = q[2];
  }
  EXPECT_NEAR(z[1] - z[0], 0.01, 5e-4);
}

// A run on a table 8 mm higher (or lower) than believed starts with the robot on the real top: the first
// 0.1 s (the posture's 1 mm drop onto the top, hands and thighs landing) is the run on the believed table
// moved by the offset, contact force for contact force. Placed for the believed table, the higher top
// was an 8 mm overlap at t = 0 (12 kN) and the lower one an 8 mm fall.
TEST(PlantErrors, ARunStartsOnTheRealTable) {
  std::vector<double> believed;
  for (const double dz : {0.0, 0.008, -0.008}) {
    sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting.yaml"),
                                        {"plant_errors.table_offset_m=[0,0," + std::to_string(dz) + "]"});
    const auto robot = sim::Robot::load(s.robot);
    const sim::PreparedRun r = sim::prepareRun(*robot, s);
    sim::Simulation simulation(r, sim::MetricsOptions{}, false);
    VecX q, v;
    simulation.cosim().plant().getState(q, v);
    EXPECT_NEAR(q[2] - r.q0[2], dz, 1e-12);
    const double weight = robot->model.totalMass() * 9.81;
    double peak = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < 200; ++k) {
      simulation.step();
      const double fz = simulation.cosim().plant().totalContactForce().z();
      peak = std::max(peak, fz);
      if (dz == 0.0) believed.push_back(fz);
      else test::keepWorst(worst, std::abs(fz - believed[k]));
    }
    EXPECT_GT(peak, weight) << dz;  // it lands within the 0.1 s
    EXPECT_LT(worst, 1e-3 * weight) << dz;
  }
}

// F/T gains scale the truth per axis; an IMU tilt rotates what it senses; the drifts are random walks of
// the given intensity (increments' SD = sigma sqrt(dt)), with the noise off.
TEST(PlantErrors, SensorGainsTiltsAndDriftsActAsSpecified) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;
  sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4);
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  p.setState(q0, VecX::Zero(m.nv));
  p.lockJoints(true);
  for (int k = 0; k < 400; ++k) p.advance();  // 0.2 s: the hands land on the table and carry load
  // A loaded sensor, every axis of its wrench non-zero: a gain ignored, or put on another axis or sensor,
  // changes the reading (the ankles' read nothing, the feet hang free).
  const Index palm = m.contacts[m.contactId("rarm_palm")].sensor;
  sim::SensorNoise quiet{0, 0, 0, 0, 0, 0, 0, 0};
  sim::PlantErrors e;
  Vec6 gain;
  gain << 1.1, 0.9, 1.05, 1.0, 0.8, 1.2;
  e.forceSensors.push_back({m.forceSensors[palm].name, gain});
  e.imus.push_back({m.imus[0].name, Vec3(0.0, 0.05, 0.0)});
  sim::SensorModel nominal(m, quiet, 1), erred(m, quiet, 1, e);
  sim::SensorReadings a, b;
  nominal.sample(p, a);
  erred.sample(p, b);
  ASSERT_GT(a.forceSensors[palm].head<3>().norm(), 20.0);
  for (Index other = 0; other < static_cast<Index>(m.forceSensors.size()); ++other)
    if (other != palm) {
      EXPECT_LT((b.forceSensors[other] - a.forceSensors[other]).norm(), 1e-12) << other;
    }
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(std::abs(a.forceSensors[palm][i]), 1e-3) << i;  // the axis is exercised
    EXPECT_NEAR(b.forceSensors[palm][i], gain[i] * a.forceSensors[palm][i], 1e-12 * a.forceSensors[palm].norm()) << i;
  }
  EXPECT_LT((b.imus[0].accel - exp3(Vec3(0.0, 0.05, 0.0)).transpose() * a.imus[0].accel).norm(), 1e-12);
  EXPECT_NEAR(b.imus[0].accel.norm(), a.imus[0].accel.norm(), 1e-12);

  sim::PlantErrors walk;
  walk.ftForceWalk = 0.5;
  walk.gyroBiasWalk = 1e-3;
  sim::SensorModel drifting(m, quiet, 1, walk);
  const double dt = 0.002;
  double sf = 0, sg = 0;
  int nf = 0, ng = 0;
  sim::SensorReadings prev, now;
  for (int k = 0; k < 3000; ++k) {
    p.setState(q0, VecX::Zero(m.nv), k * dt);
    drifting.sample(p, now);
    if (k > 0) {
      for (std::size_t s = 0; s < now.forceSensors.size(); ++s)
        for (int i = 0; i < 3; ++i, ++nf) sf += std::pow(now.forceSensors[s][i] - prev.forceSensors[s][i], 2);
      for (int i = 0; i < 3; ++i, ++ng) sg += std::pow(now.imus[0].gyro[i] - prev.imus[0].gyro[i], 2);
    }
    prev = now;
  }
  EXPECT_NEAR(std::sqrt(sf / nf), 0.5 * std::sqrt(dt), 0.03 * 0.5 * std::sqrt(dt));
  EXPECT_NEAR(std::sqrt(sg / ng), 1e-3 * std::sqrt(dt), 0.05 * 1e-3 * std::sqrt(dt));
}

// Lost command frames never reach the firmware (about the given share); lost state frames leave the layer
// with the joint's previous frame.
TEST(PlantErrors, TheBusLosesFramesAtTheGivenRate) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  sim::CosimParams c;
  c.errors.commandLoss = 0.3;
  c.errors.stateLoss = 1.0;
  c.errors.latencyJitterTicks = 10;
  sim::Cosim cs(m, test::dmcJaxonUrdf(), scene, c);
  cs.reset(q0, VecX::Zero(m.nv));
  sim::PostureHold wb(m, q0, sim::ControllerSettings{});
  cs.step(wb);
  const std::uint32_t firstTick = cs.stateFrames()[0].tick;
  while (cs.time() < 1.0) cs.step(wb);
  EXPECT_EQ(cs.stateFrames()[0].tick, firstTick);  // every later state frame was lost
  long accepted = 0, frames = 0;
  for (const auto& s : cs.firmware()) accepted += s.rx.accepted;
  frames = 500L * static_cast<long>(cs.firmware().size());  // 1 s of 500 Hz frames, every joint
  EXPECT_NEAR(static_cast<double>(accepted) / frames, 0.7, 0.02);
  EXPECT_EQ(cs.framesRejected(), 0);  // in order despite the jitter: none stale
}

TEST(PlantErrors, BadValuesNameTheFileAndTheKey) {
  expectErrorsKey("plant_errors: {mass_scale: 0}\n", {"plant_errors.mass_scale", "> 0"});
  expectErrorsKey("plant_errors: {links: {NO_SUCH_LINK: {mass_scale: 1.1}}}\n", {"plant_errors.links.NO_SUCH_LINK", "no link"});
  expectErrorsKey("plant_errors: {joints: {NO_SUCH_JOINT: {friction_scale: 1.1}}}\n", {"plant_errors.joints.NO_SUCH_JOINT"});
  expectErrorsKey("plant_errors: {friction_scale: -1}\n", {"plant_errors.friction_scale", ">= 0"});
  expectErrorsKey("plant_errors: {bus: {command_loss: 1.5}}\n", {"plant_errors.bus.command_loss", "[0, 1]"});
  expectErrorsKey("plant_errors: {bus: {latency_jitter_ticks: -2}}\n", {"plant_errors.bus.latency_jitter_ticks"});
  expectErrorsKey("plant_errors: {drift: {gyro_bias_radps_per_sqrt_s: -1e-3}}\n", {"plant_errors.drift.gyro_bias_radps_per_sqrt_s"});
  expectErrorsKey("plant_errors: {payloads: [{link: NO_SUCH_LINK, mass_kg: 2}]}\n", {"plant_errors.payloads[0].link"});
  expectErrorsKey("plant_errors: {payloads: [{link: x, mass_kg: 0}]}\n", {"plant_errors.payloads[0].mass_kg"});
  expectErrorsKey("plant_errors: {budget: {mass_scale: 1.5}}\n", {"plant_errors.budget.mass_scale", "< 1"});
  expectErrorsKey("plant_errors: {stiffness: 3}\n", {"plant_errors.stiffness", "unknown key"});
  expectErrorsKey("plant_errors: {joint_stiffness_Nm_per_rad: -1}\n", {"plant_errors.joint_stiffness_Nm_per_rad", ">= 0"});
  expectErrorsKey("plant_errors: {joints: {RLEG_JOINT3: {damping_Nms_per_rad: -2}}}\n",
                  {"plant_errors.joints.RLEG_JOINT3.damping_Nms_per_rad", ">= 0"});
}

// A budget is drawn from the seed into explicit entries within its bounds; the run folder's scenario.yaml
// holds them (no budget), and reading it back gives the same plant errors.
TEST(PlantErrors, ABudgetIsDrawnFromTheSeedWithinItsBoundsAndWrittenOut) {
  const Model& m = test::dmcJaxon();
  sim::PlantErrors e;
  e.budget.massScale = 0.05;
  e.budget.jointOffset = 0.01;
  e.budget.ftGain = 0.02;
  e.budget.tableOffset = Vec3(0, 0, 0.01);
  const sim::PlantErrors a = sim::drawPlantErrors(m, e, 7), b = sim::drawPlantErrors(m, e, 7);
  const sim::PlantErrors c = sim::drawPlantErrors(m, e, 8);
  ASSERT_FALSE(a.links.empty());
  EXPECT_TRUE(a.budget.empty());
  EXPECT_EQ(a.joints.size(), m.actuated.size());
  EXPECT_EQ(a.forceSensors.size(), m.forceSensors.size());
  double maxScale = 0, maxOffset = 0;
  bool differs = false;
  for (std::size_t i = 0; i < a.links.size(); ++i) {
    EXPECT_EQ(a.links[i].massScale, b.links[i].massScale);
    differs = differs || a.links[i].massScale != c.links[i].massScale;
    maxScale = std::max(maxScale, std::abs(a.links[i].massScale - 1.0));
  }
  for (const auto& j : a.joints) test::keepWorst(maxOffset, std::abs(j.zeroOffset));
  double maxGain = 0;
  for (const auto& f : a.forceSensors) test::keepWorst(maxGain, (f.gain - Vec6::Ones()).cwiseAbs().maxCoeff());
  // Uniform within each bound: the largest of many draws (33 offsets, 24 gains) is near its bound; an
  // ignored bound (nothing drawn) or a misplaced one fails. The table's one draw is only non-zero.
  EXPECT_TRUE(differs);
  EXPECT_LE(maxScale, 0.05);
  EXPECT_GT(maxScale, 0.03);
  EXPECT_LE(maxOffset, 0.01);
  EXPECT_GT(maxOffset, 0.006);
  EXPECT_LE(maxGain, 0.02);
  EXPECT_GT(maxGain, 0.012);
  EXPECT_LE(std::abs(a.tableOffset.z()), 0.01);
  EXPECT_NE(a.tableOffset.z(), 0.0);
  EXPECT_EQ(a.tableOffset.x(), 0.0);  // no budget on x, y: nothing drawn there
  // A draw the reader would refuse (explicit 0.45 rad + up to 0.1) is an error, not a file that cannot load.
  sim::PlantErrors far;
  far.joints.push_back({m.jointNames[m.actuated[0]], 0.45, 1.0});
  far.budget.jointOffset = 0.1;
  std::uint64_t seed = 1;
  bool refused = false;
  for (; seed < 40 && !refused; ++seed) {
    try {
      sim::drawPlantErrors(m, far, seed, "far.yaml");
    } catch (const ConfigError& err) {
      refused = std::string(err.what()).find("far.yaml: plant_errors.budget.joint_offset_rad") != std::string::npos;
    }
  }
  EXPECT_TRUE(refused);

  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting.yaml"),
                                      {"plant_errors.budget.mass_scale=0.05", "plant_errors.budget.joint_offset_rad=0.01"});
  const auto robot = sim::Robot::load(s.robot);
  const sim::PreparedRun r = sim::prepareRun(*robot, s);
  const std::string once = sim::resolvedScenarioYaml(r.scenario);
  EXPECT_EQ(once.find("budget: {mass_scale: 0.05"), std::string::npos);
  EXPECT_NE(once.find("zero_offset_rad"), std::string::npos);
  const std::string p = test::scratchDir("pe_resolved") + "/resolved.yaml";
  std::ofstream(p) << once;
  const sim::Scenario again = sim::loadScenario(p);
  const std::string twice = sim::resolvedScenarioYaml(sim::prepareRun(*robot, again).scenario);
  EXPECT_EQ(twice.substr(twice.find('\n')), once.substr(once.find('\n')));
}
