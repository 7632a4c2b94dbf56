// The actuator model against its motor data, and the full loop (plant + actuators + firmware + frames).
#include "test_support.hpp"

#include "cosim.hpp"
#include "posture.hpp"
#include "posture_hold.hpp"
#include "run.hpp"
#include "simulation.hpp"

#include "../src/config/json.hpp"

#include <chrono>
#include <filesystem>
#include <sstream>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

using namespace dmc;


TEST(Actuator, StallTorqueAndNoLoadSpeedMatchTheMotorData) {
  const Model& m = test::dmcJaxon();
  sim::ActuatorParams p;
  p.motor = m.motors[m.jointId("RLEG_JOINT3")];
  const double V = p.motor.bus_voltage, ktr = p.motor.torque_constant * p.motor.gear_ratio;
  sim::Actuator a(p, 1);
  for (int k = 0; k < 4000; ++k) a.tick(true, 0.1, 0.0, 25e-6);  // stalled at 10 % duty
  EXPECT_NEAR(a.jointTorque(0.0), ktr * 0.1 * V / p.motor.resistance, 1e-6);
  // No load: the joint spins up until the back-EMF balances the voltage.
  sim::Actuator b(p, 1);
  double w = 0.0;
  const double J = p.motor.reflectedInertia();
  for (int k = 0; k < 400000; ++k) {  // 10 s
    b.tick(true, 0.1, w, 25e-6);
    w += b.jointTorque(w) / J * 25e-6;
  }
  EXPECT_NEAR(w, 0.1 * V / ktr, 1e-3 * 0.1 * V / ktr);
  // Friction opposes motion and the bridge off stops the current.
  p.coulombFriction = 3.0;
  p.viscousFriction = 0.5;
  sim::Actuator c(p, 1);
  EXPECT_NEAR(c.jointTorque(1.0), -3.0 * std::tanh(1.0 / p.frictionSmoothing) - 0.5, 1e-12);
  for (int k = 0; k < 400; ++k) c.tick(true, 0.1, 0.0, 25e-6);
  for (int k = 0; k < 400; ++k) c.tick(false, 0.0, 0.0, 25e-6);
  EXPECT_EQ(c.current(), 0.0);
}

// The encoder's count is floor(q * counts per rad) modulo 2^16, on either side of zero and at exact
// multiples of a count (where floor and truncation part for negative angles).
TEST(Actuator, TheEncoderCountsDownwardsBelowZero) {
  sim::ActuatorParams p;
  p.motor.gear_ratio = 100.0;
  p.encoderCountsPerRev = 4096.0;
  const sim::Actuator a(p, 1);
  const double perRad = p.motor.gear_ratio / (2.0 * M_PI) * p.encoderCountsPerRev;
  auto expected = [&](double q) { return static_cast<std::uint16_t>(static_cast<std::int64_t>(std::floor(q * perRad)) & 0xFFFF); };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-70.0, 70.0);
  for (int k = 0; k < 20000; ++k) {
    const double q = angle(rng);
    ASSERT_EQ(a.encoder(q), expected(q)) << q;
  }
  for (int c : {-65537, -65536, -4097, -2, -1, 0, 1, 2, 65535, 65536}) {
    const double q = c / perRad;  // at (or a rounding off) count c
    ASSERT_EQ(a.encoder(q), expected(q)) << c;
    ASSERT_EQ(a.encoder(std::nextafter(q, -1e9)), expected(std::nextafter(q, -1e9))) << c;
  }
  EXPECT_EQ(a.encoder(-0.5 / perRad), 0xFFFF);  // half a count below zero is count -1
  EXPECT_EQ(a.encoder(0.5 / perRad), 0);
}

TEST(Cosim, SittingPostureHoldsWithTheFirmwareInTheLoop) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;
  sim::Cosim cs(m, test::dmcJaxonUrdf(), scene, sim::CosimParams{});
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  cs.reset(q0, VecX::Zero(m.nv));
  sim::PostureHold wb(m, q0, sim::ControllerSettings{});
  const auto start = std::chrono::steady_clock::now();
  const double duration = 2.0;
  while (cs.time() < duration - 1e-9) cs.step(wb);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  VecX q, v;
  cs.plant().getState(q, v);
  EXPECT_LT((q.head<3>() - q0.head<3>()).norm(), 0.02);  // the pelvis stays put (m)
  double worstJoint = 0.0;
  for (Index b = 1; b < m.nbodies; ++b) test::keepWorst(worstJoint, std::abs(q[m.idxQ[b]] - q0[m.idxQ[b]]));
  EXPECT_LT(worstJoint, 0.05);  // rad: stiff position control against gravity and friction
  for (const auto& s : cs.firmware()) {
    EXPECT_EQ(s.faults, 0);
    EXPECT_EQ(s.mode, DMC_FW_MODE_POSITION);
  }
  EXPECT_EQ(cs.framesRejected(), 0);
  const double weight = m.totalMass() * 9.80665;
  EXPECT_NEAR(cs.plant().totalContactForce().z(), weight, 0.03 * weight);
  RecordProperty("real_time_factor", std::to_string(duration / wall));
  RecordProperty("worst_joint_error_rad", std::to_string(worstJoint));
}

namespace {
/// Records the plant's truth at every frame (500 Hz), at identical instants whatever the mechanical step.
struct Recorder : sim::WholeBodyLayer {
  Recorder(sim::Cosim& c, sim::WholeBodyLayer& w) : cs(c), inner(w) {}
  void update(double t, const std::vector<dmc_fw_state_frame>& j, const sim::SensorReadings& s,
              std::vector<dmc_fw_command>& cmd) override {
    inner.update(t, j, s, cmd);
    VecX q, v;
    cs.plant().getState(q, v);
    qs.push_back(q);
    const auto& c = cs.plant().contacts();
    VecX f(static_cast<Eigen::Index>(c.size()));
    for (std::size_t i = 0; i < c.size(); ++i) f[static_cast<Eigen::Index>(i)] = c[i].force.z();
    fz.push_back(f);
  }
  sim::Cosim& cs;
  sim::WholeBodyLayer& inner;
  std::vector<VecX> qs, fz;
};

std::unique_ptr<Recorder> runDrop(int ticksPerStep, double duration,
                                  sim::Integrator integrator = sim::SceneParams{}.integrator) {
  const Model& m = test::dmcJaxon();
  sim::SceneParams scene;
  scene.integrator = integrator;
  // A push on the chest while it lands: impacts, load shifts between hands and thighs, position loops.
  sim::Disturbance push;
  push.link = "CHEST_LINK2";
  push.point = Vec3(0.15, 0, 0.25);
  push.force = Vec3(-150, 40, 0);
  push.start = 0.1;
  push.duration = 0.2;
  scene.disturbances.push_back(push);
  sim::CosimParams p;
  p.ticksPerMechanicalStep = ticksPerStep;
  static std::vector<std::unique_ptr<sim::Cosim>> keep;  // the recorder refers to its co-simulation
  static std::vector<std::unique_ptr<sim::PostureHold>> holds;
  keep.push_back(std::make_unique<sim::Cosim>(m, test::dmcJaxonUrdf(), scene, p));
  sim::Cosim& cs = *keep.back();
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  // Dropped 1 cm onto the table.
  VecX qs = q0;
  qs[2] += 0.01;
  cs.reset(qs, VecX::Zero(m.nv));
  holds.push_back(std::make_unique<sim::PostureHold>(m, q0, sim::ControllerSettings{}));
  auto rec = std::make_unique<Recorder>(cs, *holds.back());
  while (cs.time() < duration - 1e-9) cs.step(*rec);
  return rec;
}

/// RMS of a - b over the run, for one component.
template <class Get>
double rmsDiff(const std::vector<VecX>& a, const std::vector<VecX>& b, Get get) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += std::pow(get(a[k]) - get(b[k]), 2);
  return std::sqrt(s / a.size());
}
}  // namespace

namespace {
/// The default multi-rate co-simulation (mechanics at 2 kHz) against the same with everything at 40 kHz.
void expectMultiRateConverges(sim::Integrator integrator) {
  const Model& m = test::dmcJaxon();
  const double duration = 0.4;
  const auto ref = runDrop(1, duration, integrator);    // mechanics, electrics and firmware all at 40 kHz
  const auto fast = runDrop(20, duration, integrator);  // the default: mechanics at 2 kHz
  ASSERT_EQ(ref->qs.size(), fast->qs.size());
  ASSERT_GT(ref->qs.size(), 150u);
  // Trajectories: RMS difference within 5 % of the reference's range of motion, per coordinate, the range
  // taken as at least 0.01 rad (5 mm for the root): below that a position-controlled joint only creeps by
  // encoder counts and stick-slip, and a percentage of nothing is no measure.
  double worstTraj = 0.0;
  std::string worstName;
  for (Index b = 0; b < m.nbodies; ++b) {
    if (b > 0 && m.jointNv[b] != 1) continue;
    const int first = b == 0 ? 0 : m.idxQ[b], count = b == 0 ? 3 : 1;  // root position, then each joint
    for (int i = first; i < first + count; ++i) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& q : ref->qs) { lo = std::min(lo, q[i]); hi = std::max(hi, q[i]); }
      const double range = std::max(hi - lo, b == 0 ? 0.005 : 0.01);
      const double e = rmsDiff(fast->qs, ref->qs, [i](const VecX& q) { return q[i]; }) / range;
      if (!(e <= worstTraj)) { worstTraj = e;  // a NaN error is the worst, not skipped
        worstName = b == 0 ? "root" : m.jointNames[b]; }
    }
  }
  EXPECT_LT(worstTraj, 0.05) << worstName;
  // Contact forces, per named contact carrying load: the impulse over each 10 ms window (what the contact
  // transmits; the exact instant of a bounce within a window is not resolved at 0.5 ms), RMS difference
  // within 5 % of the reference's RMS. The instantaneous 500 Hz samples are reported too.
  double worstForce = 0.0, worstInstant = 0.0;
  int compared = 0;
  const std::size_t window = 5;
  for (std::size_t c = 0; c < m.contacts.size(); ++c) {
    const auto get = [c](const VecX& f) { return f[static_cast<Eigen::Index>(c)]; };
    std::vector<VecX> wr, wf;
    for (std::size_t k = 0; k + window <= ref->fz.size(); k += window) {
      VecX a = VecX::Zero(1), b = VecX::Zero(1);
      for (std::size_t i = k; i < k + window; ++i) { a[0] += get(ref->fz[i]) / window; b[0] += get(fast->fz[i]) / window; }
      wr.push_back(a);
      wf.push_back(b);
    }
    double s = 0, si = 0;
    for (const auto& f : wr) s += f[0] * f[0];
    for (const auto& f : ref->fz) si += get(f) * get(f);
    const double rms = std::sqrt(s / wr.size()), rmsi = std::sqrt(si / ref->fz.size());
    if (rmsi < 10.0) {  // the soles: no load (the feet hang free of the floor)
      EXPECT_NE(m.contacts[c].name.find("sole"), std::string::npos) << m.contacts[c].name << " carries no load";
      continue;
    }
    ++compared;
    const double e = rmsDiff(wf, wr, [](const VecX& f) { return f[0]; }) / rms;
    const double ei = rmsDiff(fast->fz, ref->fz, get) / rmsi;
    std::printf("  %s: rms %.1f N, 10 ms impulses differ by %.2f %%, 2 ms samples by %.2f %%\n",
                m.contacts[c].name.c_str(), rmsi, 100 * e, 100 * ei);
    test::keepWorst(worstForce, e);
    test::keepWorst(worstInstant, ei);
  }
  EXPECT_LT(worstForce, 0.05);
  // The sitting robot lands on both palms and both thighs: all four must have been compared.
  EXPECT_EQ(compared, 4) << "loaded contacts compared";
  ::testing::Test::RecordProperty("worst_trajectory_error_of_range", std::to_string(worstTraj));
  ::testing::Test::RecordProperty("worst_contact_impulse_error_of_rms", std::to_string(worstForce));
  ::testing::Test::RecordProperty("worst_contact_sample_error_of_rms", std::to_string(worstInstant));
  std::printf("multi-rate vs 40 kHz: trajectories %.2f %% of range (%s), contact impulses %.2f %% of RMS, "
              "2 ms samples %.2f %%\n", 100 * worstTraj, worstName.c_str(), 100 * worstForce, 100 * worstInstant);
}
}  // namespace

// The default (the contact-implicit Euler, first order) and the other integrators, each against itself at
// 40 kHz. Kutta's explicit third order is the closest on the impulses but not on the trajectories: its worst
// is an arm joint, where the palm's friction chatters at 0.5 ms (see KickedElasticArms... below).
TEST(Cosim, MultiRateMechanicsConvergesToTheAll40kHzReference) {
  expectMultiRateConverges(sim::Integrator::LinearlyImplicitEuler);
}
TEST(Cosim, MultiRateMechanicsConvergesWithKutta3) { expectMultiRateConverges(sim::Integrator::Kutta3); }

// The explicit one-evaluation integrator (plant.integrator: semi_implicit_euler) is first order too.
TEST(Cosim, MultiRateMechanicsConvergesWithSemiImplicitEulerToo) {
  expectMultiRateConverges(sim::Integrator::SemiImplicitEuler);
}

// The second-order Rosenbrock method, implicit in the same terms as the default.
TEST(Cosim, MultiRateMechanicsConvergesWithRosenbrock2) { expectMultiRateConverges(sim::Integrator::Rosenbrock2); }

namespace {
/// Experiment A's scene with the shoulders and elbows elastic (harmonic drives, 3e4 N m/rad) and both palms
/// kicked sideways (400 N for 50 ms at 0.5 s): the standard deviation of the right palm's true lateral
/// force over [1.5, 2.5] s, N.
double palmChatterAfterAKick(const std::string& integrator, int ticksPerStep) {
  std::string joints;
  for (const char* arm : {"RARM", "LARM"})
    for (int k = 0; k < 4; ++k)
      joints += std::string(joints.empty() ? "" : ", ") + arm + "_JOINT" + std::to_string(k) +
                ": {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}";
  const sim::Scenario s = sim::loadScenario(
      test::sourcePath("scenarios/sitting_push.yaml"),
      {"plant_errors.joints={" + joints + "}", "duration=2.5", "plant.integrator=" + integrator,
       "timing.ticks_per_mechanical_step=" + std::to_string(ticksPerStep),
       "disturbances=[{link: RARM_LINK7, point: [0, 0, -0.1], force: [0, 400, 0], start: 0.5, duration: 0.05}, "
       "{link: LARM_LINK7, point: [0, 0, -0.1], force: [0, -400, 0], start: 0.5, duration: 0.05}]"});
  const auto robot = sim::Robot::load(s.robot);
  const sim::PreparedRun run = sim::prepareRun(*robot, s);
  sim::Simulation simulation(run, sim::MetricsOptions{}, true);
  const auto palm = static_cast<std::size_t>(robot->model.find(Model::NameKind::Contact, "rarm_palm"));
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  while (!simulation.finished()) {
    simulation.step();
    const double t = simulation.cosim().plant().time();
    if (t < 1.5) continue;
    const double fy = simulation.cosim().plant().contacts()[palm].force.y();
    sum += fy;
    sum2 += fy * fy;
    ++n;
  }
  EXPECT_GT(n, 1000);
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}
}  // namespace

// Why the default integrator is implicit in the contact velocities: with elastic arms only the forearm's
// mass is behind a palm, so the friction's viscous stick (3e4 N s/m under a loaded palm) is too stiff for
// an explicit step of 0.5 ms. Kicked, the palms chatter between +-mu f_n under Kutta's explicit method and
// do not come back; at a quarter of the step they settle, and so do they under the contact-implicit Euler.
TEST(Cosim, KickedElasticArmsDoNotChatterUnderTheContactImplicitIntegrator) {
  const double implicitEuler = palmChatterAfterAKick("implicit_euler", 20);
  const double reference = palmChatterAfterAKick("rk3", 5);
  const double explicitRk3 = palmChatterAfterAKick("rk3", 20);
  std::printf("right palm's lateral force SD after the kick: implicit Euler %.1f N, rk3 at a quarter step %.1f N, "
              "rk3 %.1f N\n", implicitEuler, reference, explicitRk3);
  EXPECT_LT(reference, 20.0);
  EXPECT_LT(implicitEuler, 20.0);
  EXPECT_GT(explicitRk3, 60.0);
}

TEST(Run, MetricsAreTheSameWhetherOrNotALogIsWritten) {
  // The planner's evaluations write no files; their estimation and ZMP figures must be the ones a logged
  // run reports (they used to be NaN without a log).
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_push.yaml"));
  s.duration = 1.5;
  s.metricsStart = 0.5;
  const std::string dir = test::scratchDir("metrics_with_and_without_log");
  const sim::RunSummary logged = sim::runScenario(s, dir);
  const sim::RunSummary bare = sim::runScenario(s, sim::RunOptions{});
  ASSERT_TRUE(std::isfinite(logged.estimationThighFzRms));
  ASSERT_TRUE(std::isfinite(logged.zmpTrackingRms));
  EXPECT_EQ(bare.estimationThighFzRms, logged.estimationThighFzRms);
  EXPECT_EQ(bare.zmpTrackingRms, logged.zmpTrackingRms);
  EXPECT_EQ(bare.landingSamples, logged.landingSamples);
  ASSERT_EQ(bare.meanFz.size(), logged.meanFz.size());
  ASSERT_FALSE(bare.meanFz.empty());
  for (std::size_t c = 0; c < bare.meanFz.size(); ++c) {
    EXPECT_EQ(bare.meanFz[c].first, logged.meanFz[c].first);
    EXPECT_EQ(bare.meanFz[c].second, logged.meanFz[c].second) << bare.meanFz[c].first;
  }
  // A static sitting run has no landing: the landing figure is null, not zero.
  EXPECT_EQ(logged.landingSamples, 0);
  EXPECT_TRUE(std::isnan(logged.landingThighFzRms));
  const std::string js = test::readAll(dir + "/summary.json");
  for (const char* key : {"\"robot\": {\"name\": \"dmc_jaxon\", \"mass_kg\": ", "\"thigh_fz_rms_N\": ",
                          "\"landing_thigh_fz_rms_N\": null", "\"tracking_rms_m\": ",
                          "\"must_be_zero_total\": 0"})
    EXPECT_NE(js.find(key), std::string::npos) << key;
}

/// summary.json without its timing line (the real-time factor).
std::string summaryWithoutTiming(const std::string& path) {
  std::istringstream in(test::readAll(path));
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("\"real_time_factor\"") == std::string::npos) out += line + "\n";
  return out;
}

TEST(Run, TheSummaryIsTheSameWhetherOrNotALogIsWritten) {
  // The metrics are computed from every frame by the Simulation, not by the log: a run folder without
  // log.csv reports the same keys and values, and so does a run without files.
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_push.yaml"));
  s.duration = 1.0;
  s.metricsStart = 0.5;
  const auto robot = sim::Robot::load(s.robot);
  sim::RunOptions logged, unlogged, bare;
  logged.outDir = test::scratchDir("summary_with_log");
  unlogged.outDir = test::scratchDir("summary_without_log");
  unlogged.writeLog = false;
  const sim::RunSummary a = sim::runScenario(*robot, s, logged), b = sim::runScenario(*robot, s, unlogged),
                        c = sim::runScenario(*robot, s, bare);
  EXPECT_TRUE(std::filesystem::exists(logged.outDir + "/log.csv"));
  EXPECT_FALSE(std::filesystem::exists(unlogged.outDir + "/log.csv"));
  const std::string ja = summaryWithoutTiming(logged.outDir + "/summary.json");
  ASSERT_NE(ja.find("\"thigh_fz_rms_N\": "), std::string::npos) << ja;
  EXPECT_EQ(ja, summaryWithoutTiming(unlogged.outDir + "/summary.json"));
  for (const sim::RunSummary* r : {&b, &c}) {
    EXPECT_EQ(r->estimationThighFzRms, a.estimationThighFzRms);
    EXPECT_EQ(r->zmpTrackingRms, a.zmpTrackingRms);
    EXPECT_EQ(r->handSlip, a.handSlip);
    EXPECT_EQ(r->peakContactForce, a.peakContactForce);
    EXPECT_EQ(r->torqueLimitedFraction, a.torqueLimitedFraction);
    EXPECT_EQ(r->velocityRatioMax, a.velocityRatioMax);
    EXPECT_EQ(r->effort, a.effort);
    EXPECT_EQ(r->meanFz, a.meanFz);
    EXPECT_EQ(r->achievedRootDx, a.achievedRootDx);
  }
}

TEST(Json, StringsAreEscapedAndNonFiniteNumbersAreNull) {
  // The one JSON writer of summary.json, best.json and dmc-model's reports: a contact or joint name with a
  // quote, a backslash or a control character must not break the file.
  EXPECT_EQ(config::jsonString("larm_palm"), "\"larm_palm\"");
  EXPECT_EQ(config::jsonString("a\"b\\c\nd\x01"), "\"a\\\"b\\\\c\\u000ad\\u0001\"");
  EXPECT_EQ(config::jsonNumber(0.125), "0.125");
  EXPECT_EQ(config::jsonNumber(NAN), "null");
  EXPECT_EQ(config::jsonNumber(INFINITY), "null");
}
