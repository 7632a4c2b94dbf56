#include "keyframes.hpp"

#include "../src/config/yaml_reader.hpp"

#include <dmc/center_of_mass.hpp>
#include <dmc/configuration.hpp>
#include <dmc/forward_kinematics.hpp>
#include <dmc/inverse_kinematics.hpp>
#include <dmc/rnea.hpp>
#include <dmc/wrench_distribution.hpp>
#include <dmc/zmp.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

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
    y.child("contacts").forEachListItem([&](const Yaml& v) {
      // Named twice, a contact would get two shares of the weight on one wrench (as in a static plan).
      if (std::find(k.contacts.begin(), k.contacts.end(), v.str()) != k.contacts.end())
        v.fail("contact '" + v.str() + "' is named twice");
      k.contacts.push_back(v.str());
    });
  }
  return k;
}

// A motion file as written: setup and cycle keyframes, the cycle count and the end hold.
struct RawMotion {
  std::vector<RawKeyframe> setup, cycle;
  int cycles = 0;
  double endHold = 0.0;
};

std::vector<RawKeyframe> readKeyframes(const Yaml& list, const std::string& name) {
  std::vector<RawKeyframe> ks;
  list.forEachListItem([&](const Yaml& y) { ks.push_back(readKeyframe(y, name + "[" + std::to_string(ks.size()) + "]")); });
  return ks;
}

RawMotion readRawMotion(const Yaml& top, KeyframeMotion& mo) {
  top.allowOnly({"format", "dt", "ramp_s", "friction", "setup", "cycle", "cycles", "end_hold_s"});
  if (top.child("format").num() != 1.0) top.child("format").fail("unsupported format (this dmc reads format 1)");
  if (top.has("dt")) mo.dt = top.child("dt").positive();
  if (top.has("ramp_s")) mo.rampS = top.child("ramp_s").positive();
  if (top.has("friction")) mo.friction = top.child("friction").positive();
  RawMotion raw;
  raw.setup = readKeyframes(top.child("setup"), "setup");
  if (top.has("cycle")) raw.cycle = readKeyframes(top.child("cycle"), "cycle");
  if (top.has("cycles")) {
    const double c = top.child("cycles").num();
    if (c < 0 || c != std::floor(c) || c > 1000) top.child("cycles").fail("must be a whole number 0 .. 1000");
    raw.cycles = static_cast<int>(c);
  }
  if (raw.cycles > 0 && raw.cycle.empty()) top.fail("cycles given but no cycle keyframes");
  if (!raw.cycle.empty() && !top.has("cycles")) top.child("cycle").fail("cycle keyframes need cycles: N");
  raw.endHold = top.has("end_hold_s") ? top.child("end_hold_s").num() : 0.0;
  if (raw.endHold < 0) top.child("end_hold_s").fail("must be >= 0");
  if (raw.setup.empty() || raw.setup[0].t != 0.0) top.child("setup").fail("the first keyframe must be at t: 0");
  if (!raw.setup[0].hasContacts) top.child("setup").fail("the first keyframe must list its contacts");
  return raw;
}

// Flattens keyframes to absolute values; omitted fields keep the previous keyframe's.
class Flattener {
 public:
  explicit Flattener(KeyframeMotion& mo) : mo_(mo) {}

  /// Appends `r` at time t, its displacements relative to `base` (the root) and `basePlaced` (the hands).
  void push(const RawKeyframe& r, double t, const Keyframe& base, const std::map<std::string, Vec3>& basePlaced) {
    if (!mo_.keyframes.empty() && !(t > mo_.keyframes.back().t))
      throw ConfigError(mo_.path + ": " + r.where + ".t: keyframe times must increase");
    cur_.t = t;
    if (r.hasRoot) cur_.root = base.root + r.root;
    for (const auto& [n, v] : r.placed) {
      const auto b = basePlaced.find(n);
      placed_[n] = (b == basePlaced.end() ? Vec3::Zero() : b->second) + v;
      if (std::find(mo_.placedContacts.begin(), mo_.placedContacts.end(), n) == mo_.placedContacts.end())
        mo_.placedContacts.push_back(n);
    }
    for (const auto& [n, v] : r.joints) joints_[n] = v;
    for (const auto& [n, v] : r.tau) tau_[n] = v;
    if (r.hasContacts) cur_.contacts = r.contacts;
    cur_.placed.assign(placed_.begin(), placed_.end());
    cur_.joints.assign(joints_.begin(), joints_.end());
    cur_.tau.assign(tau_.begin(), tau_.end());
    mo_.keyframes.push_back(cur_);
  }
  /// The hands' displacements so far (where a cycle starts from).
  const std::map<std::string, Vec3>& placed() const { return placed_; }

 private:
  KeyframeMotion& mo_;
  Keyframe cur_;
  std::map<std::string, Vec3> placed_;
  std::map<std::string, double> joints_, tau_;
};

void flatten(const RawMotion& raw, KeyframeMotion& mo) {
  Flattener f(mo);
  for (const auto& r : raw.setup) f.push(r, r.t, Keyframe{}, {});
  for (int c = 0; c < raw.cycles; ++c) {
    const Keyframe base = mo.keyframes.back();
    const std::map<std::string, Vec3> basePlaced = f.placed();
    for (const auto& r : raw.cycle) {
      if (!(r.t > 0)) throw ConfigError(mo.path + ": " + r.where + ".t: cycle times are after the cycle's start (> 0)");
      f.push(r, base.t + r.t, base, basePlaced);
      mo.keyframes.back().cycle = c;
    }
  }
  if (raw.endHold > 0) {
    Keyframe last = mo.keyframes.back();
    last.t += raw.endHold;
    mo.keyframes.push_back(last);
  }
}

/// The motion of a parsed (and edited) file; `path` names it in errors.
KeyframeMotion readMotion(const YAML::Node& root, const std::string& path) {
  const Yaml top = Yaml::config(root, path);
  KeyframeMotion mo;
  mo.path = path;
  flatten(readRawMotion(top, mo), mo);
  if (mo.keyframes.size() < 2) top.fail("a motion needs at least two keyframes");
  return mo;
}

}  // namespace

struct MotionTemplate::Parsed {
  std::string path;
  YAML::Node root;  // never changed: every use edits a deep copy
  /// A copy of the file with `edits` applied (YAML::Clone only reads the original: thread-safe).
  YAML::Node edited(const std::vector<std::string>& edits) const {
    YAML::Node copy = YAML::Clone(root);
    config::applyEdits(copy, edits);
    return copy;
  }
};

MotionTemplate MotionTemplate::load(const std::string& path) {
  MotionTemplate t;
  t.parsed_ = std::make_shared<const Parsed>(Parsed{path, config::parseConfigFile(path)});
  return t;
}

const std::string& MotionTemplate::path() const {
  if (!parsed_) throw std::logic_error("MotionTemplate: used before load");
  return parsed_->path;
}

KeyframeMotion MotionTemplate::withEdits(const std::vector<std::string>& edits) const {
  const std::string label = edits.empty() ? path() : path() + " (with edits)";
  return readMotion(parsed_->edited(edits), label);
}

std::string MotionTemplate::yamlWithEdits(const std::vector<std::string>& edits) const {
  path();  // loaded
  YAML::Emitter out;
  out << parsed_->edited(edits);
  return out.c_str();
}

std::optional<double> MotionTemplate::number(const std::string& keyPath) const {
  path();
  double v = 0.0;
  if (!config::numberAt(parsed_->root, keyPath, v)) return std::nullopt;
  return v;
}

bool MotionTemplate::has(const std::string& keyPath) const {
  path();
  return config::hasPath(parsed_->root, keyPath);
}

KeyframeMotion loadKeyframeMotion(const std::string& file, const std::vector<std::string>& edits) {
  return MotionTemplate::load(file).withEdits(edits);
}

namespace {

double minimumJerk(double u) {
  u = std::min(1.0, std::max(0.0, u));
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

/// The value of `name` in a keyframe's list (the last entry of that name), `zero` when it has none.
template <class T>
T valueOf(const std::vector<std::pair<std::string, T>>& list, const std::string& name, const T& zero) {
  T v = zero;
  for (const auto& p : list)
    if (p.first == name) v = p.second;
  return v;
}

/// From a to b at minimum-jerk phase u.
template <class T>
T between(const T& a, const T& b, double u) {
  return T(a + u * (b - a));
}

// The motion's names resolved on the model, and its contact timeline: which keyframe segment an instant
// is in, which contacts a keyframe has, and the contacts' load shares.
class Timeline {
 public:
  Timeline(const Model& m, const KeyframeMotion& mo) : m_(m), mo_(mo) {}

  Index contactIndex(const std::string& n, const std::string& where) const {
    const Index c = m_.find(Model::NameKind::Contact, n);
    if (c != kInvalidIndex) return c;
    throw ConfigError(mo_.path + ": " + where + ": the robot has no contact '" + n + "'");
  }
  Index jointIndex(const std::string& n, const std::string& where) const {
    const Index b = m_.find(Model::NameKind::Joint, n);
    if (b != kInvalidIndex && m_.isActuated(b)) return b;
    throw ConfigError(mo_.path + ": " + where + ": the robot has no one-degree-of-freedom joint '" + n + "'");
  }
  /// Every name of every keyframe against the model.
  void checkNames() const {
    for (std::size_t i = 0; i < mo_.keyframes.size(); ++i) {
      const Keyframe& k = mo_.keyframes[i];
      const std::string where = "keyframe " + std::to_string(i) + " (t " + std::to_string(k.t) + " s)";
      for (const auto& c : k.contacts) contactIndex(c, where + ".contacts");
      for (const auto& p : k.placed) contactIndex(p.first, where + ".hands");
      for (const auto& p : k.joints) jointIndex(p.first, where + ".joints");
      for (const auto& p : k.tau) jointIndex(p.first, where + ".tau");
    }
  }
  /// The keyframe that starts the segment of time t.
  std::size_t segment(double t) const {
    std::size_t i = 0;
    while (i + 2 < mo_.keyframes.size() && t >= mo_.keyframes[i + 1].t) ++i;
    return i;
  }
  bool inKeyframe(std::size_t i, std::size_t c) const {
    for (const auto& name : mo_.keyframes[i].contacts)
      if (m_.contacts[c].name == name) return true;
    return false;
  }
  /// Load share of contact c at time t: 1 inside a contact interval, ramping (minimum jerk) to 0 over rampS
  /// before the interval ends (if the next keyframe drops it) and after it starts (if the previous did not
  /// have it); 0 outside.
  double loadShare(double t, std::size_t c) const {
    const std::size_t i = segment(t);
    if (!inKeyframe(i, c)) return 0.0;
    double w = 1.0;
    // The contact's whole interval [a, b) over consecutive keyframes that have it.
    const std::size_t last = mo_.keyframes.size() - 1;
    std::size_t i0 = i, i1 = i;
    while (i0 > 0 && inKeyframe(i0 - 1, c)) --i0;
    while (i1 + 1 < last && inKeyframe(i1 + 1, c)) ++i1;
    const double a = mo_.keyframes[i0].t, b = mo_.keyframes[i1 + 1].t;
    const bool makes = i0 > 0, breaks = i1 + 1 < last && !inKeyframe(i1 + 1, c);
    const double ramp = std::min(mo_.rampS, 0.5 * (b - a));
    if (makes) w = std::min(w, minimumJerk((t - a) / ramp));
    if (breaks) w = std::min(w, minimumJerk((b - t) / ramp));
    return w;
  }

 private:
  const Model& m_;
  const KeyframeMotion& mo_;
};

// A contact placed by inverse kinematics: its initial placement and the joints of its own limb.
struct Placed {
  Index contact;
  SE3 initial;
  std::vector<Index> dofs;
  std::vector<IkTask> task;  // one task, reused per sample: inverseKinematics allocates nothing then
  IkWorkspace ik;
};

/// The placed contacts at the initial posture (d holds its frame placements). Each moves the joints of its
/// own limb: from its body up to (not including) the first branching body (the chest for an arm), and
/// never a body another placed chain also passes through.
std::vector<Placed> placedContacts(const Model& m, const KeyframeMotion& mo, const Timeline& tl, const Data& d) {
  std::vector<Placed> placed;
  for (const auto& n : mo.placedContacts) {
    const Index k = tl.contactIndex(n, "hands");
    placed.push_back({k, d.oMf[m.contacts[k].frame], {}, {}, {}});
  }
  std::vector<int> count(static_cast<std::size_t>(m.nbodies), 0), children(static_cast<std::size_t>(m.nbodies), 0);
  for (Index b = 1; b < m.nbodies; ++b) ++children[static_cast<std::size_t>(m.parent[b])];
  for (const auto& p : placed)
    for (Index b = m.frames[m.contacts[p.contact].frame].body; b > 0; b = m.parent[b]) ++count[static_cast<std::size_t>(b)];
  for (auto& p : placed) {
    for (Index b = m.frames[m.contacts[p.contact].frame].body; b > 0; b = m.parent[b]) {
      if (count[static_cast<std::size_t>(b)] > 1) break;
      if (m.isActuated(b)) p.dofs.push_back(m.idxV[b]);
      if (children[static_cast<std::size_t>(m.parent[b])] > 1) break;  // the limb starts here
    }
    if (p.dofs.empty())
      throw ConfigError(mo.path + ": contact '" + m.contacts[p.contact].name + "' has no joints of its own to place it");
    p.task.assign(1, IkTask{});
    p.task[0].frame = m.contacts[p.contact].frame;
    p.ik.fit(m, p.task.size(), p.dofs.size());
  }
  return placed;
}

constexpr double kMaxPlanSamples = 1e6;

/// Samples of the plan (one every dt, both ends included), empty.
PlanTrajectory emptyPlan(const KeyframeMotion& mo) {
  const double T = mo.keyframes.back().t;
  const double steps = T / mo.dt;
  // Each sample holds every contact's plan and a posture: a million (half an hour at 2 ms) is far beyond any
  // motion, and a dt of 1e-9 s or a keyframe at 1e7 s asked for more memory than the machine has.
  if (!(steps <= kMaxPlanSamples))
    throw ConfigError(mo.path + ": dt: the motion's length (" + std::to_string(T) + " s) is " + std::to_string(steps) +
                      " samples of dt (" + std::to_string(mo.dt) + " s): at most 1e6");
  if (steps < 1.0 || std::abs(steps - std::round(steps)) > 1e-6)
    throw ConfigError(mo.path + ": dt: the motion's length (" + std::to_string(T) + " s) must be a whole number (>= 1) of dt (" +
                      std::to_string(mo.dt) + " s)");
  PlanTrajectory plan;
  plan.dt = mo.dt;
  plan.floatingBase = true;
  plan.samples.resize(static_cast<std::size_t>(std::llround(steps)) + 1);
  return plan;
}

double sampleTime(const KeyframeMotion& mo, std::size_t s) { return std::min(mo.keyframes.back().t, mo.dt * static_cast<double>(s)); }

// Phase 1 -- the postures: at every sample the root and the joint offsets interpolated between keyframes,
// the placed contacts by inverse kinematics (warm-started from the last sample), inside the joint ranges;
// and the planned torque offsets.
class PostureSampler {
 public:
  PostureSampler(const Model& m, const KeyframeMotion& mo, const Timeline& tl, const VecX& q0, Data& d)
      : m_(m), mo_(mo), tl_(tl), q0_(q0), d_(d), q_(q0), placed_(placedContacts(m, mo, tl, d)), isLimb_(m.nv, false) {
    for (const auto& p : placed_)
      for (Index v : p.dofs) isLimb_[static_cast<std::size_t>(v)] = true;
  }

  void sample(double t, PlanSample& ps, PlanReport& rep) {
    const std::size_t i = tl_.segment(t);
    const Keyframe& A = mo_.keyframes[i];
    const Keyframe& B = mo_.keyframes[i + 1];
    const double u = minimumJerk((t - A.t) / (B.t - A.t));
    q_.head<3>() = q0_.head<3>() + A.root + u * (B.root - A.root);
    q_.segment<4>(3) = q0_.segment<4>(3);
    for (Index b = 1; b < m_.nbodies; ++b)
      if (m_.isActuated(b) && !isLimb_[static_cast<std::size_t>(m_.idxV[b])])
        q_[m_.idxQ[b]] = q0_[m_.idxQ[b]] + jointValue(A.joints, B.joints, b, u);
    for (auto& p : placed_) {
      const std::string& name = m_.contacts[p.contact].name;
      IkTask& task = p.task[0];
      task.target = p.initial;
      task.target.p += between(valueOf(A.placed, name, Vec3(Vec3::Zero())), valueOf(B.placed, name, Vec3(Vec3::Zero())), u);
      const IkResult r = inverseKinematics(m_, d_, p.ik, q_, p.task, p.dofs, 60, 1e-7, 1e-3, 0.1);
      rep.ikMaxError = std::max(rep.ikMaxError, r.error);
    }
    checkRanges(t);
    ps.q = q_;
    ps.tau = VecX::Zero(m_.numActuated());
    int j = 0;
    for (Index b = 1; b < m_.nbodies; ++b)
      if (m_.isActuated(b)) ps.tau[j++] = jointValue(A.tau, B.tau, b, u);
  }

 private:
  double jointValue(const std::vector<std::pair<std::string, double>>& a, const std::vector<std::pair<std::string, double>>& b,
                    Index joint, double u) const {
    return between(valueOf(a, m_.jointNames[joint], 0.0), valueOf(b, m_.jointNames[joint], 0.0), u);
  }
  // The motion must stay inside the joint ranges.
  void checkRanges(double t) const {
    for (Index b = 1; b < m_.nbodies; ++b) {
      if (!m_.isActuated(b)) continue;
      const Index iq = m_.idxQ[b];
      if (q_[iq] < m_.lowerPositionLimit[iq] - 1e-9 || q_[iq] > m_.upperPositionLimit[iq] + 1e-9)
        throw ConfigError(mo_.path + ": at t " + std::to_string(t) + " s joint " + m_.jointNames[b] + " leaves its range (" +
                          std::to_string(q_[iq]) + " rad)");
    }
  }

  const Model& m_;
  const KeyframeMotion& mo_;
  const Timeline& tl_;
  const VecX& q0_;
  Data& d_;
  VecX q_;
  std::vector<Placed> placed_;
  std::vector<bool> isLimb_;  // per velocity index: moved by a placed contact's inverse kinematics
};

// Phase 2 -- velocities and accelerations by central differences (zero at the ends: the motion rests there).
void differentiate(const Model& m, PlanTrajectory& plan) {
  const std::size_t n = plan.samples.size();
  for (std::size_t s = 0; s < n; ++s) {
    PlanSample& ps = plan.samples[s];
    ps.v = VecX::Zero(m.nv);
    ps.a = VecX::Zero(m.nv);
    if (s == 0 || s + 1 == n) continue;
    const VecX back = difference(m, plan.samples[s - 1].q, ps.q), fwd = difference(m, ps.q, plan.samples[s + 1].q);
    ps.v = (back + fwd) / (2 * plan.dt);
    ps.a = (fwd - back) / (plan.dt * plan.dt);
  }
}

/// The contacts' states at every sample and their load shares (shares[s * nc + c]); fzMax follows the share.
std::vector<double> contactStates(const Model& m, const KeyframeMotion& mo, const Timeline& tl, PlanTrajectory& plan) {
  const std::size_t nc = m.contacts.size();
  std::vector<double> shares(nc * plan.samples.size());
  for (std::size_t s = 0; s < plan.samples.size(); ++s) {
    const double t = sampleTime(mo, s);
    const std::size_t i = tl.segment(t);
    PlanSample& ps = plan.samples[s];
    ps.contacts.assign(nc, PlanContact{});
    for (std::size_t c = 0; c < nc; ++c) {
      shares[s * nc + c] = tl.loadShare(t, c);
      ps.contacts[c].inContact = tl.inKeyframe(i, c);
      ps.contacts[c].fzMax = m.contacts[c].limitFz(20.0 + 5000.0 * shares[s * nc + c]);
    }
  }
  return shares;
}

// Phases 3-6 at one sample: the wrench the contacts must supply (the inverse dynamics' root rows), spread
// over the contacts in contact by load share, f_z, n_x, n_y distributed for the motion's ZMP, and the
// planned joint torques checked against the limits.
class WrenchPlanner {
 public:
  WrenchPlanner(const Model& m, const KeyframeMotion& mo, Data& d)
      : m_(m), mo_(mo), d_(d), dist_(static_cast<int>(m.contacts.size())), dc_(m.contacts.size()),
        out_(m.contacts.size()), fext_(m.contacts.size()) {}

  /// `share`: the sample's load shares, per contact.
  void sample(double t, const double* share, PlanSample& ps, PlanReport& rep) {
    // Phase 3: the inverse dynamics' root rows, in world axes about the world origin.
    forwardKinematics(m_, d_, ps.q);
    updateFramePlacements(m_, d_);
    const VecX& id = rnea(m_, d_, ps.q, ps.v, ps.a);
    const Mat3 R = Quat(ps.q[6], ps.q[3], ps.q[4], ps.q[5]).normalized().toRotationMatrix();
    const Vec3 F = R * id.head<3>(), N = R * id.segment<3>(3) + ps.q.head<3>().cross(R * id.head<3>());  // about the world origin
    const double wsum = support(ps, share, t);
    const int k = spread(F, share, wsum);
    // Phase 5: f_z, n_x, n_y distributed for the motion's ZMP.
    const DistributionStatus st = dist_.solve(dc_.data(), k, zmp(F, N), out_.data());
    if (st != DistributionStatus::Optimal) ++rep.distributionNotOptimal;
    checkTorques(ps, rep);
  }

 private:
  // Phase 4a: the contacts in contact (active_), their summed load share and the ZMP's height (the
  // paper's rule, zmpPlaneHeight: the unsensed contacts in contact -- the thighs --, else the sensed ones).
  double support(const PlanSample& ps, const double* share, double t) {
    double wsum = 0;
    active_.clear();
    for (std::size_t c = 0; c < m_.contacts.size(); ++c) {
      if (!ps.contacts[c].inContact) continue;
      active_.push_back(static_cast<Index>(c));
      wsum += share[c];
    }
    if (active_.empty() || !(wsum > 1e-9))
      throw ConfigError(mo_.path + ": at t " + std::to_string(t) + " s no contact carries the robot");
    zh_ = zmpPlaneHeight(m_, d_, [&](std::size_t c) { return ps.contacts[c].inContact; });
    return wsum;
  }
  Vec3 zmp(const Vec3& F, const Vec3& N) const {
    return Vec3((zh_ * F.x() - N.y()) / F.z(), (zh_ * F.y() + N.x()) / F.z(), zh_);
  }
  // Phase 4b: each active contact's reference force, the total in proportion to its load share.
  int spread(const Vec3& F, const double* share, double wsum) {
    int k = 0;
    for (Index c : active_) {
      const ContactSurface& contact = m_.contacts[static_cast<std::size_t>(c)];
      const SE3& X = d_.oMf[contact.frame];
      DistributionContact& e = dc_[static_cast<std::size_t>(k++)];
      e = DistributionContact{};
      e.placement = X;
      e.sizeX = contact.size_x;
      e.sizeY = contact.size_y;
      e.friction = mo_.friction;
      const double w = share[static_cast<std::size_t>(c)] / wsum;
      e.reference.head<3>() = X.R.transpose() * (w * F);
      e.fzMin = 0.0;
      e.fzMax = contact.limitFz(20.0 + 5000.0 * share[static_cast<std::size_t>(c)]);
    }
    return k;
  }
  // Phase 6: the distributed wrenches into the sample; tau = ID(q, v, a) - J^T w + offsets against the limits.
  void checkTorques(PlanSample& ps, PlanReport& rep) {
    std::size_t nf = 0;
    for (Index c : active_) {
      PlanContact& pc = ps.contacts[static_cast<std::size_t>(c)];
      pc.wrench = out_[nf];
      FrameWrench& fw = fext_[nf++];
      fw.frame = m_.contacts[static_cast<std::size_t>(c)].frame;
      fw.reference = ReferenceFrame::Local;
      fw.wrench = Force(pc.wrench.head<3>(), pc.wrench.tail<3>());
    }
    const VecX& tau = rnea(m_, d_, ps.q, ps.v, ps.a, fext_.data(), nf);
    int j = 0;
    for (Index b = 1; b < m_.nbodies; ++b) {
      if (!m_.isActuated(b)) continue;
      const double total = tau[m_.idxV[b]] + ps.tau[j++];
      const double lim = m_.effortLimit[m_.idxV[b]];
      if (std::isfinite(lim) && lim > 0 && std::abs(total) / lim > rep.torqueRatioMax) {
        rep.torqueRatioMax = std::abs(total) / lim;
        rep.torqueRatioJoint = m_.jointNames[b];
      }
    }
  }

  const Model& m_;
  const KeyframeMotion& mo_;
  Data& d_;
  WrenchDistributor dist_;
  std::vector<DistributionContact> dc_;
  std::vector<Vec6> out_;
  std::vector<FrameWrench> fext_;
  std::vector<Index> active_;
  double zh_ = 0.0;
};

}  // namespace

PlanTrajectory planFromKeyframes(const Model& m, const KeyframeMotion& mo, const VecX& q0, PlanReport* report) {
  if (!m.hasFreeFlyer()) throw ConfigError(mo.path + ": keyframe motions need a floating-base robot");
  const Timeline tl(m, mo);
  tl.checkNames();
  Data d(m);
  forwardKinematics(m, d, q0);
  updateFramePlacements(m, d);
  PostureSampler postures(m, mo, tl, q0, d);  // the placed contacts' initial placements: from d, at q0
  PlanTrajectory plan = emptyPlan(mo);
  PlanReport rep;
  // 1. q per sample (inverse kinematics of the placed contacts), the torque offsets.
  for (std::size_t s = 0; s < plan.samples.size(); ++s) postures.sample(sampleTime(mo, s), plan.samples[s], rep);
  // The contacts' states and load shares (with their ramps) per sample.
  const std::vector<double> shares = contactStates(m, mo, tl, plan);
  // 2. v and a by central differences.
  differentiate(m, plan);
  // 3.-6. the required wrench, spread by share, distributed to the ZMP; the torques against the limits.
  WrenchPlanner wrenches(m, mo, d);
  const std::size_t nc = m.contacts.size();
  for (std::size_t s = 0; s < plan.samples.size(); ++s)
    wrenches.sample(sampleTime(mo, s), shares.data() + s * nc, plan.samples[s], rep);
  rep.plannedRootDisplacementY = plan.samples.back().q[1] - plan.samples.front().q[1];
  if (report) *report = rep;
  return plan;
}

}  // namespace dmc::sim
