#include "keyframes.hpp"

#include "../src/config/yaml_reader.hpp"

#include <dmc/center_of_mass.hpp>
#include <dmc/configuration.hpp>
#include <dmc/forward_kinematics.hpp>
#include <dmc/inverse_kinematics.hpp>
#include <dmc/rnea.hpp>
#include <dmc/wrench_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace dmc::sim {
namespace {

using config::Yaml;

// One keyframe as written: every field optional.
struct RawKeyframe {
  std::string where;
  double t = 0;
  bool hasRoot = false, hasContacts = false;
  Vec3 root = Vec3::Zero();
  std::map<std::string, Vec3> placed;
  std::map<std::string, double> joints, tau;
  std::vector<std::string> contacts;
};

RawKeyframe readKeyframe(const Yaml& y, const std::string& where) {
  y.allowOnly({"t", "root", "hands", "joints", "tau", "contacts"});
  RawKeyframe k;
  k.where = where;
  k.t = y.child("t").num();
  if (y.has("root")) { k.hasRoot = true; k.root = y.child("root").vec3(); }
  if (y.has("hands")) y.child("hands").forEachMapItem([&](const std::string& n, const Yaml& v) { k.placed[n] = v.vec3(); });
  if (y.has("joints")) y.child("joints").forEachMapItem([&](const std::string& n, const Yaml& v) { k.joints[n] = v.num(); });
  if (y.has("tau")) y.child("tau").forEachMapItem([&](const std::string& n, const Yaml& v) { k.tau[n] = v.num(); });
  if (y.has("contacts")) {
    k.hasContacts = true;
    y.child("contacts").forEachListItem([&](const Yaml& v) { k.contacts.push_back(v.str()); });
  }
  return k;
}

double minimumJerk(double u) {
  u = std::min(1.0, std::max(0.0, u));
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

}  // namespace

KeyframeMotion loadKeyframeMotion(const std::string& file, const std::vector<std::string>& edits) {
  YAML::Node root = config::parseYamlFile(file, config::readTextFile(file));
  config::applyEdits(root, edits);
  const std::string path = edits.empty() ? file : file + " (with edits)";
  const Yaml top(root, path);
  top.allowOnly({"format", "dt", "ramp_s", "friction", "setup", "cycle", "cycles", "end_hold_s"});
  if (top.child("format").num() != 1.0) top.child("format").fail("unsupported format (this dmc reads format 1)");
  KeyframeMotion mo;
  mo.path = path;
  if (top.has("dt")) mo.dt = top.child("dt").positive();
  if (top.has("ramp_s")) mo.rampS = top.child("ramp_s").positive();
  if (top.has("friction")) mo.friction = top.child("friction").positive();
  std::vector<RawKeyframe> setup, cycle;
  top.child("setup").forEachListItem([&](const Yaml& y) { setup.push_back(readKeyframe(y, "setup[" + std::to_string(setup.size()) + "]")); });
  if (top.has("cycle"))
    top.child("cycle").forEachListItem([&](const Yaml& y) { cycle.push_back(readKeyframe(y, "cycle[" + std::to_string(cycle.size()) + "]")); });
  int cycles = 0;
  if (top.has("cycles")) {
    const double c = top.child("cycles").num();
    if (c < 0 || c != std::floor(c) || c > 1000) top.child("cycles").fail("must be a whole number 0 .. 1000");
    cycles = static_cast<int>(c);
  }
  if (cycles > 0 && cycle.empty()) top.fail("cycles given but no cycle keyframes");
  if (!cycle.empty() && !top.has("cycles")) top.child("cycle").fail("cycle keyframes need cycles: N");
  const double endHold = top.has("end_hold_s") ? top.child("end_hold_s").num() : 0.0;
  if (endHold < 0) top.child("end_hold_s").fail("must be >= 0");
  if (setup.empty() || setup[0].t != 0.0) top.child("setup").fail("the first keyframe must be at t: 0");
  if (!setup[0].hasContacts) top.child("setup").fail("the first keyframe must list its contacts");

  // Flatten with absolute values; omitted fields keep the previous keyframe's.
  Keyframe cur;
  std::map<std::string, Vec3> placed;
  std::map<std::string, double> joints, tau;
  auto push = [&](const RawKeyframe& r, double t, const Keyframe& base, const std::map<std::string, Vec3>& basePlaced) {
    if (!mo.keyframes.empty() && !(t > mo.keyframes.back().t))
      throw ModelError(path + ": " + r.where + ".t: keyframe times must increase");
    cur.t = t;
    if (r.hasRoot) cur.root = base.root + r.root;
    for (const auto& [n, v] : r.placed) {
      const auto b = basePlaced.find(n);
      placed[n] = (b == basePlaced.end() ? Vec3::Zero() : b->second) + v;
      if (std::find(mo.placedContacts.begin(), mo.placedContacts.end(), n) == mo.placedContacts.end()) mo.placedContacts.push_back(n);
    }
    for (const auto& [n, v] : r.joints) joints[n] = v;
    for (const auto& [n, v] : r.tau) tau[n] = v;
    if (r.hasContacts) cur.contacts = r.contacts;
    cur.placed.assign(placed.begin(), placed.end());
    cur.joints.assign(joints.begin(), joints.end());
    cur.tau.assign(tau.begin(), tau.end());
    mo.keyframes.push_back(cur);
  };
  for (const auto& r : setup) push(r, r.t, Keyframe{}, {});
  for (int c = 0; c < cycles; ++c) {
    const Keyframe base = mo.keyframes.back();
    const std::map<std::string, Vec3> basePlaced = placed;
    for (const auto& r : cycle) {
      if (!(r.t > 0)) throw ModelError(path + ": " + r.where + ".t: cycle times are after the cycle's start (> 0)");
      push(r, base.t + r.t, base, basePlaced);
    }
  }
  if (endHold > 0) {
    Keyframe last = mo.keyframes.back();
    last.t += endHold;
    mo.keyframes.push_back(last);
  }
  if (mo.keyframes.size() < 2) top.fail("a motion needs at least two keyframes");
  return mo;
}

PlanTrajectory planFromKeyframes(const Model& m, const KeyframeMotion& mo, const VecX& q0, PlanReport* report) {
  if (!m.hasFreeFlyer()) throw ModelError(mo.path + ": keyframe motions need a floating-base robot");
  const std::size_t nc = m.contacts.size();
  // Names against the model.
  auto contactIndex = [&](const std::string& n, const std::string& where) -> Index {
    for (std::size_t k = 0; k < nc; ++k)
      if (m.contacts[k].name == n) return static_cast<Index>(k);
    throw ModelError(mo.path + ": " + where + ": the robot has no contact '" + n + "'");
  };
  auto jointIndex = [&](const std::string& n, const std::string& where) -> Index {
    for (Index b = 1; b < m.nbodies; ++b)
      if (m.jointNames[b] == n && m.jointNv[b] == 1) return b;
    throw ModelError(mo.path + ": " + where + ": the robot has no one-degree-of-freedom joint '" + n + "'");
  };
  std::vector<int> actuatedOf(static_cast<std::size_t>(m.nbodies), -1);
  {
    int j = 0;
    for (Index b = 1; b < m.nbodies; ++b)
      if (m.jointNv[b] == 1) actuatedOf[static_cast<std::size_t>(b)] = j++;
  }
  for (std::size_t i = 0; i < mo.keyframes.size(); ++i) {
    const std::string where = "keyframe " + std::to_string(i) + " (t " + std::to_string(mo.keyframes[i].t) + " s)";
    for (const auto& c : mo.keyframes[i].contacts) contactIndex(c, where + ".contacts");
    for (const auto& p : mo.keyframes[i].placed) contactIndex(p.first, where + ".hands");
    for (const auto& p : mo.keyframes[i].joints) jointIndex(p.first, where + ".joints");
    for (const auto& p : mo.keyframes[i].tau) jointIndex(p.first, where + ".tau");
  }

  Data d(m);
  forwardKinematics(m, d, q0);
  updateFramePlacements(m, d);
  // Placed contacts: their initial placements and the arm joints that move them (from the chest out: the
  // joints below the first body the placed chains share).
  struct Placed {
    Index contact;
    SE3 initial;
    std::vector<Index> dofs;
    std::vector<IkTask> task;  // one task, reused per sample: inverseKinematics allocates nothing then
    IkWorkspace ik;
  };
  std::vector<Placed> placed;
  for (const auto& n : mo.placedContacts) {
    const Index k = contactIndex(n, "hands");
    placed.push_back({k, d.oMf[m.contacts[k].frame], {}, {}, {}});
  }
  {
    // Each placed contact moves the joints of its own limb: from its body up to (not including) the first
    // branching body (the chest for an arm), and never a body another placed chain also passes through.
    std::vector<int> count(static_cast<std::size_t>(m.nbodies), 0), children(static_cast<std::size_t>(m.nbodies), 0);
    for (Index b = 1; b < m.nbodies; ++b) ++children[static_cast<std::size_t>(m.parent[b])];
    for (const auto& p : placed)
      for (Index b = m.frames[m.contacts[p.contact].frame].body; b > 0; b = m.parent[b]) ++count[static_cast<std::size_t>(b)];
    for (auto& p : placed) {
      for (Index b = m.frames[m.contacts[p.contact].frame].body; b > 0; b = m.parent[b]) {
        if (count[static_cast<std::size_t>(b)] > 1) break;
        if (m.jointNv[b] == 1) p.dofs.push_back(m.idxV[b]);
        if (children[static_cast<std::size_t>(m.parent[b])] > 1) break;  // the limb starts here
      }
      if (p.dofs.empty()) throw ModelError(mo.path + ": contact '" + m.contacts[p.contact].name + "' has no joints of its own to place it");
      p.task.assign(1, IkTask{});
      p.task[0].frame = m.contacts[p.contact].frame;
      p.ik.fit(m, p.task.size(), p.dofs.size());
    }
  }

  const double T = mo.keyframes.back().t;
  const double steps = T / mo.dt;
  if (steps < 1.0 || std::abs(steps - std::round(steps)) > 1e-6)
    throw ModelError(mo.path + ": dt: the motion's length (" + std::to_string(T) + " s) must be a whole number (>= 1) of dt (" +
                     std::to_string(mo.dt) + " s)");
  const std::size_t n = static_cast<std::size_t>(std::llround(steps)) + 1;
  PlanTrajectory plan;
  plan.dt = mo.dt;
  plan.floatingBase = true;
  plan.samples.resize(n);
  PlanReport rep;
  VecX q = q0;
  std::vector<double> share(nc);
  std::vector<double> shares(nc * n);  // per sample and contact: the load share (used twice below)
  const int na = m.numActuated();

  // Load share of contact c at time t: 1 inside a contact interval, ramping (minimum jerk) to 0 over rampS
  // before the interval ends (if the next keyframe drops it) and after it starts (if the previous did not
  // have it); 0 outside.
  auto inKf = [&](std::size_t i, Index c) {
    for (const auto& nme : mo.keyframes[i].contacts)
      if (m.contacts[static_cast<std::size_t>(c)].name == nme) return true;
    return false;
  };
  auto segment = [&](double t) {
    std::size_t i = 0;
    while (i + 2 < mo.keyframes.size() && t >= mo.keyframes[i + 1].t) ++i;
    return i;
  };
  auto loadShare = [&](double t, Index c) {
    const std::size_t i = segment(t);
    if (!inKf(i, c)) return 0.0;
    double w = 1.0;
    // The contact's whole interval [a, b) over consecutive keyframes that have it.
    std::size_t i0 = i, i1 = i;
    while (i0 > 0 && inKf(i0 - 1, c)) --i0;
    while (i1 + 1 < mo.keyframes.size() - 1 && inKf(i1 + 1, c)) ++i1;
    const double a = mo.keyframes[i0].t, b = mo.keyframes[i1 + 1].t;
    const bool makes = i0 > 0, breaks = i1 + 1 < mo.keyframes.size() - 1 && !inKf(i1 + 1, c);
    const double ramp = std::min(mo.rampS, 0.5 * (b - a));
    if (makes) w = std::min(w, minimumJerk((t - a) / ramp));
    if (breaks) w = std::min(w, minimumJerk((b - t) / ramp));
    return w;
  };

  for (std::size_t s = 0; s < n; ++s) {
    const double t = std::min(T, mo.dt * static_cast<double>(s));
    const std::size_t i = segment(t);
    const Keyframe& A = mo.keyframes[i];
    const Keyframe& B = mo.keyframes[i + 1];
    const double u = minimumJerk((t - A.t) / (B.t - A.t));
    auto lerp3 = [&](const std::vector<std::pair<std::string, Vec3>>& a, const std::vector<std::pair<std::string, Vec3>>& b,
                     const std::string& name) {
      Vec3 va = Vec3::Zero(), vb = Vec3::Zero();
      for (const auto& p : a) if (p.first == name) va = p.second;
      for (const auto& p : b) if (p.first == name) vb = p.second;
      return Vec3(va + u * (vb - va));
    };
    auto lerp1 = [&](const std::vector<std::pair<std::string, double>>& a, const std::vector<std::pair<std::string, double>>& b,
                     const std::string& name) {
      double va = 0, vb = 0;
      for (const auto& p : a) if (p.first == name) va = p.second;
      for (const auto& p : b) if (p.first == name) vb = p.second;
      return va + u * (vb - va);
    };
    // Root, joint offsets, then the placed contacts by inverse kinematics (warm-started from the last sample).
    q.head<3>() = q0.head<3>() + A.root + u * (B.root - A.root);
    q.segment<4>(3) = q0.segment<4>(3);
    for (Index b = 1; b < m.nbodies; ++b) {
      if (m.jointNv[b] != 1) continue;
      bool armJoint = false;
      for (const auto& p : placed) armJoint = armJoint || std::find(p.dofs.begin(), p.dofs.end(), m.idxV[b]) != p.dofs.end();
      if (!armJoint) q[m.idxQ[b]] = q0[m.idxQ[b]] + lerp1(A.joints, B.joints, m.jointNames[b]);
    }
    for (auto& p : placed) {
      IkTask& task = p.task[0];
      task.target = p.initial;
      task.target.p += lerp3(A.placed, B.placed, m.contacts[p.contact].name);
      const IkResult r = inverseKinematics(m, d, p.ik, q, p.task, p.dofs, 60, 1e-7, 1e-3, 0.1);
      rep.ikMaxError = std::max(rep.ikMaxError, r.error);
    }
    // Joint limits: the motion must stay inside them.
    for (Index b = 1; b < m.nbodies; ++b) {
      if (m.jointNv[b] != 1) continue;
      const Index iq = m.idxQ[b];
      if (q[iq] < m.lowerPositionLimit[iq] - 1e-9 || q[iq] > m.upperPositionLimit[iq] + 1e-9)
        throw ModelError(mo.path + ": at t " + std::to_string(t) + " s joint " + m.jointNames[b] + " leaves its range (" +
                         std::to_string(q[iq]) + " rad)");
    }
    PlanSample& ps = plan.samples[s];
    ps.q = q;
    ps.tau = VecX::Zero(na);
    for (Index b = 1; b < m.nbodies; ++b)
      if (m.jointNv[b] == 1) ps.tau[actuatedOf[static_cast<std::size_t>(b)]] = lerp1(A.tau, B.tau, m.jointNames[b]);
    ps.contacts.assign(nc, PlanContact{});
    for (std::size_t c = 0; c < nc; ++c) share[c] = shares[s * nc + c] = loadShare(t, static_cast<Index>(c));
    for (std::size_t c = 0; c < nc; ++c) {
      ps.contacts[c].inContact = inKf(i, static_cast<Index>(c));
      ps.contacts[c].fzMax = 20.0 + 5000.0 * share[c];
    }
  }
  // Velocities and accelerations by central differences (zero at the ends: the motion rests there).
  for (std::size_t s = 0; s < n; ++s) {
    PlanSample& ps = plan.samples[s];
    ps.v = VecX::Zero(m.nv);
    ps.a = VecX::Zero(m.nv);
    if (s == 0 || s + 1 == n) continue;
    const VecX back = difference(m, plan.samples[s - 1].q, ps.q), fwd = difference(m, ps.q, plan.samples[s + 1].q);
    ps.v = (back + fwd) / (2 * mo.dt);
    ps.a = (fwd - back) / (mo.dt * mo.dt);
  }
  // Wrenches: what the contacts must supply (the inverse dynamics' root rows), spread by load share, f_z,
  // n_x, n_y distributed for the motion's ZMP; then the joint torques.
  WrenchDistributor dist(static_cast<int>(nc));
  std::vector<DistributionContact> dc(nc);
  std::vector<Vec6> out(nc);
  std::vector<FrameWrench> fext(nc);
  for (std::size_t s = 0; s < n; ++s) {
    PlanSample& ps = plan.samples[s];
    const double t = std::min(T, mo.dt * static_cast<double>(s));
    forwardKinematics(m, d, ps.q);
    updateFramePlacements(m, d);
    const VecX& id = rnea(m, d, ps.q, ps.v, ps.a);
    const Mat3 R = Quat(ps.q[6], ps.q[3], ps.q[4], ps.q[5]).normalized().toRotationMatrix();
    const Vec3 F = R * id.head<3>(), N = R * id.segment<3>(3) + ps.q.head<3>().cross(R * id.head<3>());  // about the world origin
    double wsum = 0, h = 0, hs = 0;
    int nh = 0, ns = 0;
    std::vector<Index> active;
    for (std::size_t c = 0; c < nc; ++c) {
      share[c] = shares[s * nc + c];
      if (!ps.contacts[c].inContact) continue;
      active.push_back(static_cast<Index>(c));
      wsum += share[c];
      const double z = d.oMf[m.contacts[c].frame].p.z();
      if (m.contacts[c].sensed()) { hs += z; ++ns; } else { h += z; ++nh; }
    }
    if (active.empty() || !(wsum > 1e-9))
      throw ModelError(mo.path + ": at t " + std::to_string(t) + " s no contact carries the robot");
    const double zh = nh ? h / nh : hs / ns;
    const Vec3 zmp((zh * F.x() - N.y()) / F.z(), (zh * F.y() + N.x()) / F.z(), zh);
    int k = 0;
    for (Index c : active) {
      const SE3& X = d.oMf[m.contacts[static_cast<std::size_t>(c)].frame];
      DistributionContact& e = dc[static_cast<std::size_t>(k++)];
      e = DistributionContact{};
      e.placement = X;
      e.sizeX = m.contacts[static_cast<std::size_t>(c)].size_x;
      e.sizeY = m.contacts[static_cast<std::size_t>(c)].size_y;
      e.friction = mo.friction;
      const double w = share[static_cast<std::size_t>(c)] / wsum;
      e.reference.head<3>() = X.R.transpose() * (w * F);
      e.fzMin = 0.0;
      e.fzMax = 20.0 + 5000.0 * share[static_cast<std::size_t>(c)];
    }
    const DistributionStatus st = dist.solve(dc.data(), k, zmp, out.data());
    if (st != DistributionStatus::Optimal) ++rep.distributionNotOptimal;
    k = 0;
    std::size_t nf = 0;
    for (Index c : active) {
      ps.contacts[static_cast<std::size_t>(c)].wrench = out[static_cast<std::size_t>(k++)];
      FrameWrench& fw = fext[nf++];
      fw.frame = m.contacts[static_cast<std::size_t>(c)].frame;
      fw.reference = ReferenceFrame::Local;
      fw.wrench = Force(ps.contacts[static_cast<std::size_t>(c)].wrench.head<3>(), ps.contacts[static_cast<std::size_t>(c)].wrench.tail<3>());
    }
    const VecX& tau = rnea(m, d, ps.q, ps.v, ps.a, fext.data(), nf);
    for (Index b = 1; b < m.nbodies; ++b) {
      if (m.jointNv[b] != 1) continue;
      const double total = tau[m.idxV[b]] + ps.tau[actuatedOf[static_cast<std::size_t>(b)]];
      const double lim = m.effortLimit[m.idxV[b]];
      if (std::isfinite(lim) && lim > 0 && std::abs(total) / lim > rep.torqueRatioMax) {
        rep.torqueRatioMax = std::abs(total) / lim;
        rep.torqueRatioJoint = m.jointNames[b];
      }
    }
  }
  rep.plannedRootDisplacementY = plan.samples.back().q[1] - plan.samples.front().q[1];
  if (report) *report = rep;
  return plan;
}

}  // namespace dmc::sim
