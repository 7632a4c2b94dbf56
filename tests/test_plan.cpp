// Time-varying plans: the plan file (round trip, errors naming file, line and column), sampling, and the
// keyframe motions' plans -- dynamically consistent, contacts placed where the motion says, loads shifted
// smoothly -- and a plan run in the co-simulation.
#include "test_support.hpp"

#include "cycle_feedback.hpp"
#include "keyframes.hpp"
#include "posture.hpp"
#include "plan.hpp"
#include "run.hpp"

#include <dmc/forward_kinematics.hpp>
#include <dmc/rnea.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <thread>
#include <sstream>

using namespace dmc;

namespace {
const sim::PlanTrajectory& sidewaysPlan() {
  static const sim::PlanTrajectory p = [] {
    const Model& m = test::dmcJaxon();
    const sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_sideways.yaml"));
    return sim::planFromKeyframes(m, sim::loadKeyframeMotion(s.planKeyframes), sim::initialConfiguration(m, s));
  }();
  return p;
}
std::string tmp(const std::string& name) {
  static const std::string dir = test::scratchDir("plans");
  return dir + "/" + name;
}
void expectPlanError(const std::string& name, const std::string& text, const std::vector<std::string>& parts) {
  const std::string p = tmp(name);
  std::ofstream(p) << text;
  try {
    sim::readPlanCsv(test::dmcJaxon(), p);
    ADD_FAILURE() << name << " was read";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Plan, TheFileRoundTripsExactlyAndBadFilesNameLineAndColumn) {
  const Model& m = test::dmcJaxon();
  sim::PlanTrajectory short_ = sidewaysPlan();
  short_.samples.resize(50);
  const std::string p = tmp("round_trip.csv");
  sim::writePlanCsv(m, short_, p, "test");
  const sim::PlanTrajectory back = sim::readPlanCsv(m, p);
  ASSERT_EQ(back.samples.size(), short_.samples.size());
  EXPECT_DOUBLE_EQ(back.dt, short_.dt);
  for (std::size_t k = 0; k < back.samples.size(); ++k) {
    EXPECT_EQ(back.samples[k].q, short_.samples[k].q);  // %.17g: bit exact
    EXPECT_EQ(back.samples[k].v, short_.samples[k].v);
    EXPECT_EQ(back.samples[k].a, short_.samples[k].a);
    EXPECT_EQ(back.samples[k].tau, short_.samples[k].tau);
    for (std::size_t c = 0; c < m.contacts.size(); ++c) {
      EXPECT_EQ(back.samples[k].contacts[c].inContact, short_.samples[k].contacts[c].inContact);
      EXPECT_EQ(back.samples[k].contacts[c].wrench, short_.samples[k].contacts[c].wrench);
    }
  }
  const std::string text = test::readAll(p);
  {  // the same file with CRLF line ends reads the same
    std::string crlf;
    for (char ch : text) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
    std::ofstream(tmp("crlf.csv")) << crlf;
    EXPECT_EQ(sim::readPlanCsv(m, tmp("crlf.csv")).samples.back().q, short_.samples.back().q);
  }
  const std::size_t header = text.find('\n') + 1, row1 = text.find('\n', header) + 1, row2 = text.find('\n', row1) + 1;
  const std::string head = text.substr(header, row1 - header);
  expectPlanError("missing_column.csv", text.substr(0, header) + head.substr(0, head.rfind(',')) + "\n", {"line 2", "is missing"});
  expectPlanError("unknown_column.csv", text.substr(0, header) + head.substr(0, head.size() - 1) + ",colour\n", {"unknown column 'colour'"});
  std::string bad = text;
  bad.replace(row1, bad.find(',', row1) - row1, "0.0x");
  expectPlanError("not_a_number.csv", bad, {"line 3", "column 't_s'", "0.0x"});
  bad = text;
  bad.replace(row2, bad.find(',', row2) - row2, "0.0031");
  expectPlanError("uneven.csv", bad, {"uniformly spaced"});
  const std::string third = text.substr(row2, text.find('\n', row2) - row2);
  bad = text.substr(0, row2) + third.substr(0, third.rfind(',')) + "\n";  // one value short
  expectPlanError("short_row.csv", bad, {"line 4"});
  std::string nan = text;
  const std::size_t c = nan.find(',', row1 + 1) + 1;
  nan.replace(c, nan.find(',', c) - c, "nan");
  expectPlanError("nan.csv", nan, {"column 'root_x_m'", "finite"});
}

TEST(Plan, SamplingInterpolatesAndTheContactShiftDelaysOnlyTheContacts) {
  const sim::PlanTrajectory& p = sidewaysPlan();
  PlanSample s = p.samples[0];
  const std::size_t k = 700;
  p.sampleAt((k + 0.5) * p.dt, s);
  EXPECT_LT((s.q.head<3>() - 0.5 * (p.samples[k].q.head<3>() + p.samples[k + 1].q.head<3>())).norm(), 1e-12);
  EXPECT_NEAR(s.q.segment<4>(3).norm(), 1.0, 1e-12);
  // Find a contact change, then check a +50 ms shift reports it 50 ms later and leaves the motion alone.
  std::size_t change = 0;
  for (std::size_t i = 1; i < p.samples.size() && !change; ++i)
    if (p.samples[i].contacts[0].inContact != p.samples[i - 1].contacts[0].inContact ||
        p.samples[i].contacts[2].inContact != p.samples[i - 1].contacts[2].inContact)
      change = i;
  ASSERT_GT(change, 0u);
  const std::size_t c = p.samples[change].contacts[0].inContact != p.samples[change - 1].contacts[0].inContact ? 0 : 2;
  PlanSample early = s, shifted = s;
  p.sampleAt(change * p.dt + 0.025, early);
  p.sampleAt(change * p.dt + 0.025, shifted, 0.05);
  EXPECT_EQ(early.contacts[c].inContact, p.samples[change].contacts[c].inContact);
  EXPECT_EQ(shifted.contacts[c].inContact, p.samples[change - 1].contacts[c].inContact);
  EXPECT_EQ(early.q, shifted.q);
  PlanSample before = s, after = s;  // the shift is 50 ms, not just more than 25: 5 ms either side of it
  p.sampleAt(change * p.dt + 0.045, before, 0.05);
  p.sampleAt(change * p.dt + 0.055, after, 0.05);
  EXPECT_EQ(before.contacts[c].inContact, p.samples[change - 1].contacts[c].inContact);
  EXPECT_EQ(after.contacts[c].inContact, p.samples[change].contacts[c].inContact);
  // Past the end: the last sample.
  p.sampleAt(1e3, s);
  EXPECT_EQ(s.q, p.samples.back().q);
}

TEST(Keyframes, ThePlanIsDynamicallyConsistentAndPutsTheHandsWhereTheMotionSays) {
  const Model& m = test::dmcJaxon();
  const sim::Scenario sc = sim::loadScenario(test::sourcePath("scenarios/sitting_sideways.yaml"));
  const sim::KeyframeMotion mo = sim::loadKeyframeMotion(sc.planKeyframes);
  const VecX q0 = sim::initialConfiguration(m, sc);
  sim::PlanReport rep;
  const sim::PlanTrajectory p = sim::planFromKeyframes(m, mo, q0, &rep);
  EXPECT_NEAR(p.duration(), mo.keyframes.back().t, 1e-9);
  EXPECT_EQ(p.samples.front().q, q0);
  EXPECT_NEAR(rep.plannedRootDisplacementY, -0.12, 1e-9);  // 4 cycles of 3 cm to the right
  EXPECT_LT(rep.ikMaxError, 1e-5);
  EXPECT_EQ(rep.distributionNotOptimal, 0);
  EXPECT_LT(rep.torqueRatioMax, 0.5);
  Data d(m);
  std::vector<FrameWrench> fext;
  double worstRoot = 0.0, worstHand = 0.0;
  int handsChecked = 0;  // loaded, planted hands compared over the next 14 ms
  for (std::size_t k = 0; k < p.samples.size(); k += 7) {
    const PlanSample& s = p.samples[k];
    fext.clear();
    double weight = 0;
    for (std::size_t c = 0; c < m.contacts.size(); ++c) {
      if (!s.contacts[c].inContact) {
        EXPECT_EQ(s.contacts[c].wrench.norm(), 0.0);
        continue;
      }
      EXPECT_GE(s.contacts[c].wrench[2], -1e-9);
      weight += s.contacts[c].wrench[2];
      fext.push_back({m.contacts[c].frame, Force(s.contacts[c].wrench.head<3>(), s.contacts[c].wrench.tail<3>()), ReferenceFrame::Local});
    }
    // The planned wrenches are what the motion needs: the root rows of ID - J^T w vanish. Relative to the
    // carried weight, which must be there (a zero or NaN weight would make the ratio meaningless).
    ASSERT_GT(weight, 0.5 * m.totalMass() * m.gravity.norm()) << "sample " << k;
    const VecX& tau = rnea(m, d, s.q, s.v, s.a, fext);
    test::keepWorst(worstRoot, tau.head<6>().norm() / weight);
    // Hands in contact stay where the motion put them (no sliding in the plan).
    forwardKinematics(m, d, s.q);
    updateFramePlacements(m, d);
    if (k + 7 < p.samples.size())
      for (const char* h : {"rarm_palm", "larm_palm"}) {
        const Index c = m.contactId(h);
        if (!s.contacts[c].inContact || !p.samples[k + 7].contacts[c].inContact) continue;
        const Vec3 now = d.oMf[m.contacts[c].frame].p;
        Data d2(m);
        forwardKinematics(m, d2, p.samples[k + 7].q);
        updateFramePlacements(m, d2);
        // Loaded contacts are still; a contact being placed (load ramping) may still be settling by the IK's tolerance.
        if (s.contacts[c].fzMax > 4000) {
          test::keepWorst(worstHand, (d2.oMf[m.contacts[c].frame].p - now).norm());
          ++handsChecked;
        }
      }
  }
  // Relative to the carried weight (N vs N, N m vs N): f_z, n_x, n_y are distributed exactly for the
  // motion's ZMP; the tangential forces and the yaw moment follow the load shares, a few N m off at most.
  EXPECT_LT(worstRoot, 1e-2);
  EXPECT_LT(worstHand, 2e-4);   // m over 14 ms
  EXPECT_GT(handsChecked, 0) << "no loaded planted hand was compared";
  RecordProperty("root_residual_rel", std::to_string(worstRoot));
  RecordProperty("planted_hand_motion_m", std::to_string(worstHand));
}

// A template read once gives, for any edits, the motion and the text that reading the file with those edits
// gives; from several threads at once too.
TEST(Keyframes, AMotionTemplateReadOnceEqualsReadingTheFileEachTime) {
  const std::string file = test::sourcePath("motions/sideways.yaml");
  const sim::MotionTemplate t = sim::MotionTemplate::load(file);
  EXPECT_EQ(t.path(), file);
  EXPECT_EQ(t.number("cycles"), std::optional<double>(4.0));
  EXPECT_TRUE(t.has("cycle"));
  EXPECT_FALSE(t.has("cycle.99"));
  EXPECT_FALSE(t.number("setup").has_value());
  const std::vector<std::vector<std::string>> edits{{}, {"cycles=1", "end_hold_s=0.5"}, {"ramp_s=0.2", "cycle.1.root.1=-0.01"}};
  auto same = [](const sim::KeyframeMotion& a, const sim::KeyframeMotion& b) {
    if (a.path != b.path || a.dt != b.dt || a.rampS != b.rampS || a.placedContacts != b.placedContacts ||
        a.keyframes.size() != b.keyframes.size())
      return false;
    for (std::size_t i = 0; i < a.keyframes.size(); ++i)
      if (a.keyframes[i].t != b.keyframes[i].t || a.keyframes[i].root != b.keyframes[i].root ||
          a.keyframes[i].placed != b.keyframes[i].placed || a.keyframes[i].joints != b.keyframes[i].joints ||
          a.keyframes[i].tau != b.keyframes[i].tau || a.keyframes[i].contacts != b.keyframes[i].contacts)
        return false;
    return true;
  };
  for (const auto& e : edits) EXPECT_TRUE(same(t.withEdits(e), sim::loadKeyframeMotion(file, e)));
  // The template itself is never edited.
  const std::string text = t.yamlWithEdits({});
  EXPECT_NE(t.yamlWithEdits({"cycles=2"}), text);
  EXPECT_EQ(t.yamlWithEdits({}), text);
  EXPECT_EQ(t.number("cycles"), std::optional<double>(4.0));
  std::vector<std::thread> threads;
  std::vector<int> ok(4, 0);
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (int r = 0; r < 5; ++r) ok[static_cast<std::size_t>(k)] += same(t.withEdits(edits[r % 3]), t.withEdits(edits[r % 3])) &&
                                                                     t.yamlWithEdits({}) == text;
    });
  for (auto& th : threads) th.join();
  for (int k = 0; k < 4; ++k) EXPECT_EQ(ok[static_cast<std::size_t>(k)], 5);
  try {
    t.withEdits({"cycle.1.root.9=1"});
    ADD_FAILURE() << "an edit past the list's end was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cycle.1.root.9"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim::MotionTemplate::load(file + ".missing"), ConfigError);
}

TEST(Keyframes, MistakesNameTheMotionFileAndTheKeyframe) {
  const Model& m = test::dmcJaxon();
  const std::string good = test::readAll(test::sourcePath("motions/sideways.yaml"));
  auto expectError = [&](const std::string& name, const std::string& text, const std::vector<std::string>& parts) {
    const std::string p = tmp(name);
    std::ofstream(p) << text;
    try {
      const sim::KeyframeMotion mo = sim::loadKeyframeMotion(p);
      sim::planFromKeyframes(m, mo, sim::initialConfiguration(m, sim::loadScenario(test::sourcePath("scenarios/sitting_sideways.yaml"))));
      ADD_FAILURE() << name << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  auto replaced = [](std::string s, const std::string& a, const std::string& b) {
    const auto at = s.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    return at == std::string::npos ? s : s.replace(at, a.size(), b);
  };
  expectError("unknown_key.yaml", replaced(good, "ramp_s: 0.25", "ramp_s: 0.25\nspeed: 2"), {"speed", "unknown key"});
  expectError("time_order.yaml", replaced(good, "{t: 0.9, hands", "{t: 0.4, hands"), {"setup[2].t", "increase"});
  expectError("no_contact.yaml", replaced(good, "contacts: [larm_palm, rleg_thigh_back, lleg_thigh_back]}", "contacts: [larm_palm, tail]}"),
              {"keyframe 1", "contacts", "tail"});
  expectError("no_joint.yaml", replaced(good, "{t: 0.9, hands", "{t: 0.9, joints: {NECK_JOINT9: 0.1}, hands"), {"joints", "NECK_JOINT9"});
  expectError("too_far.yaml", replaced(good, "rarm_palm: [0.035, 0.0, 0.03]", "rarm_palm: [0.035, 0.0, 3.0]"), {"leaves its range"});
  expectError("first.yaml", replaced(good, "{t: 0.0, contacts", "{t: 0.1, contacts"), {"setup", "t: 0"});
  expectError("uneven_dt.yaml", replaced(good, "dt: 0.002", "dt: 0.0023"), {"dt", "whole number"});
  expectError("hold.yaml", replaced(good, "end_hold_s: 1.0", "end_hold_s: -1.0"), {"end_hold_s", ">= 0"});
  expectError("no_cycles.yaml", replaced(good, "cycles: 4\n", ""), {"cycle", "cycles: N"});
}

// The whole chain on a plan: the first cycle's lift, shift and landing in the co-simulation under the
// online system, the root following the plan to the right.
TEST(Keyframes, TheSidewaysPlanRunsInTheCoSimulationAndTheRootFollowsIt) {
  sim::Scenario s = sim::loadScenario(test::sourcePath("scenarios/sitting_sideways.yaml"));
  s.duration = 5.2;  // through the first landing (cycle 1: lift at 3.2-3.6 s, shift to 4.2 s, land by 4.6 s)
  const std::string out = test::scratchDir("sideways_first_cycle");
  const sim::RunSummary r = sim::runScenario(s, out);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.faults, 0u);
  EXPECT_NEAR(r.achievedRootDy, -0.03, 0.01);  // the first 3 cm
  EXPECT_TRUE(std::filesystem::exists(out + "/plan.csv"));
  const std::string summary = test::readAll(out + "/summary.json");
  EXPECT_NE(summary.find("\"achieved_root_dy_m\""), std::string::npos);
  RecordProperty("achieved_root_dy_m", std::to_string(r.achievedRootDy));
}

// The cycle feedback (sim/cycle_feedback.hpp): a cycle's shift moves its pelvis from the cycle's last root
// keyframe (the landing) and each hand from its own step on, and everything after; re-planning keeps the plan
// up to the last unchanged keyframe.
TEST(CycleFeedback, AShiftMovesThePelvisFromItsLandingAndTheHandsFromTheirStepsAndKeepsThePlanSoFar) {
  const Model& m = test::dmcJaxon();
  const sim::KeyframeMotion mo = sim::loadKeyframeMotion(test::sourcePath("motions/sideways.yaml"));
  const sim::MotionCycles cycles(mo);
  ASSERT_EQ(cycles.first.size(), 4u);
  sim::KeyframeMotion shifted = mo;
  const Vec3 d(0.01, -0.005, 0.0);
  sim::shiftCycle(shifted, cycles, 1, d);
  const std::size_t k0 = cycles.first[1], kr = sim::rootCorrectionKeyframe(mo, cycles, 1);
  EXPECT_EQ(kr, k0 + 3);  // weight onto the hands, lift, shift, land
  EXPECT_EQ(mo.keyframes[kr].root.z(), mo.keyframes[0].root.z());  // the landing: the pelvis back down
  // Each hand's step in cycle 1 (motions/sideways.yaml: the right hand's at 2.9 s, the left's at 4.2 s):
  // its first keyframe from k0 on whose placement differs from the one before.
  auto placedAt = [&](std::size_t k, const std::string& name) -> const Vec3* {
    for (const auto& [n, v] : mo.keyframes[k].placed)
      if (n == name) return &v;
    return nullptr;
  };
  ASSERT_EQ(mo.placedContacts.size(), 2u);
  std::map<std::string, std::size_t> step;
  for (const std::string& n : mo.placedContacts)
    for (std::size_t k = k0; k < mo.keyframes.size() && !step.count(n); ++k) {
      ASSERT_TRUE(placedAt(k, n) && placedAt(k - 1, n)) << n << " keyframe " << k;
      if (*placedAt(k, n) != *placedAt(k - 1, n)) step[n] = k;
    }
  ASSERT_EQ(step.size(), 2u) << "both hands step in cycle 1";
  ASSERT_LT(std::max(step.begin()->second, step.rbegin()->second), cycles.first[2]);  // inside the cycle
  EXPECT_NE(step.begin()->second, step.rbegin()->second);  // one after the other: the rule is per hand
  std::size_t firstChanged = mo.keyframes.size();
  for (std::size_t k = 0; k < mo.keyframes.size(); ++k) {
    const sim::Keyframe &a = mo.keyframes[k], &b = shifted.keyframes[k];
    const bool rootMoved = !(b.root - a.root).isZero(0.0);
    EXPECT_EQ(rootMoved, k >= kr) << k;
    if (rootMoved) {
      EXPECT_LT((b.root - a.root - d).norm(), 1e-15) << k;
      firstChanged = std::min(firstChanged, k);
    }
    for (std::size_t h = 0; h < a.placed.size(); ++h) {
      const std::string& n = a.placed[h].first;
      ASSERT_EQ(b.placed[h].first, n);
      const Vec3 delta = b.placed[h].second - a.placed[h].second;
      if (k < step.at(n)) {
        EXPECT_TRUE(delta.isZero(0.0)) << n << " keyframe " << k;
      } else {
        EXPECT_LT((delta - d).norm(), 1e-15) << n << " keyframe " << k;
        firstChanged = std::min(firstChanged, k);
      }
    }
  }
  ASSERT_LT(firstChanged, mo.keyframes.size());
  EXPECT_GT(firstChanged, k0);  // the cycle's first keyframe (weight onto the hands) moves nothing
  EXPECT_LT((shifted.keyframes.back().root - mo.keyframes.back().root - d).norm(), 1e-15);  // and it carries on
  const VecX q0 = sim::sittingConfiguration(m, sim::TableParams{});
  const sim::PlanTrajectory a = sim::planFromKeyframes(m, mo, q0), b = sim::planFromKeyframes(m, shifted, q0);
  const double keep = mo.keyframes[firstChanged - 1].t;
  double before = 0.0, after = 0.0;
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    test::keepWorst(i * a.dt <= keep ? before : after, (a.samples[i].q - b.samples[i].q).norm());
  EXPECT_EQ(before, 0.0);
  EXPECT_GT(after, 0.009);
}
