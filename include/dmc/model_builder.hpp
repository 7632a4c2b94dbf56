// ModelBuilder: turns a link/joint tree description (as a URDF states it) into a Model, validating it.
// Fixed joints are merged into their parent body; bodies are ordered depth-first from the root.
//
// Tolerance (docs/robot-description.md, "Tolerance and warnings"): what is physically harmless is accepted
// and reported as a DescriptionWarning (the builder never prints); what cannot become a valid model
// (negative or NaN mass, an inertia outside the tolerance, a loop, an unknown link) is a DescriptionError.
//   * a link with mass 0 or no <inertial> is a massless frame (a zero-mass link's rotational inertia is
//     dropped, with a warning if an entry exceeds 1e-12 kg m^2);
//   * principal moments >= -eps*s and the triangle inequality within eps*s, s = max(largest principal
//     moment, mass * (1 mm)^2), eps = inertiaTolerance (1e-6): the rounding is clamped (negative moments to
//     0, the largest moment down to the sum of the other two) and warned about;
//   * a moving joint whose child subtree carries no mass (a massless moving leaf) is held fixed at q = 0,
//     and so is a revolute one whose rigid subtree has no moment of inertia about its axis (an
//     inertialess moving leaf: point masses on the axis);
//   * a moving body without mass whose subtree carries mass is kept (warning);
//   * a mimic joint is an independent joint of its own (warning).
#pragma once

#include <dmc/model.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dmc {

/// A tolerated defect of a description: accepted (possibly fixed up) and reported.
struct DescriptionWarning {
  std::string code;     ///< the kind: inertia_fixed_up, inertia_without_mass, massless_moving_body,
                        ///< massless_moving_leaf, inertialess_moving_leaf, joint_without_limits,
                        ///< mimic_independent, unnamed_robot, unresolved_mesh
  std::string element;  ///< "link 'x'", "joint 'y'", "robot"
  std::string message;  ///< "<source>: <element>: <reason>", printable as it is
};

/// How a URDF <mimic> joint becomes part of the model. Only Independent is implemented: the mimic joint is
/// a joint with a coordinate of its own (the coupling is not modelled). Follow (the mimic angle is
/// multiplier * q_source + offset, no coordinate of its own) is rejected as not implemented.
enum class MimicPolicy { Independent, Follow };

struct LinkSpec {
  std::string name;
  std::optional<Inertia> inertia;  ///< in the link frame; empty = the description gives none
};

enum class JointSpecType { Fixed, Revolute, Continuous, Prismatic };

struct JointSpec {
  std::string name;
  JointSpecType type = JointSpecType::Revolute;
  std::string parent, child;  ///< link names
  SE3 origin;                 ///< child link frame in the parent link frame at q = 0
  Vec3 axis = Vec3::UnitZ();  ///< in the child link frame (need not be normalized)
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
  std::string mimic;            ///< the joint this one mimics (URDF <mimic joint=...>), empty: none
  double mimicMultiplier = 1.0, mimicOffset = 0.0;
};

/// The result of accepting a rotational inertia within the tolerance: `error` non-empty = rejected;
/// `fixed` non-empty = accepted after clamping the rounding (what was changed), `I` the accepted inertia.
struct InertiaAcceptance {
  Mat3 I = Mat3::Zero();
  std::string error, fixed;
};

/// The tolerance rule for a rotational inertia about the CoM of a body of mass `mass` (see the top of this
/// file): finite, symmetric, principal moments >= -eps*s, triangle inequality within eps*s, with
/// s = max(largest principal moment, mass * 1e-6 m^2). The accepted rounding is clamped; an inertia that
/// needs no clamping is returned bit for bit. The Simbody plant applies the same function per link.
inline InertiaAcceptance acceptRotationalInertia(const Mat3& I, double mass, double eps) {
  InertiaAcceptance r;
  r.I = I;
  if (!I.allFinite()) { r.error = "inertia has a non-finite entry"; return r; }
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + I.cwiseAbs().maxCoeff())) {
    r.error = "inertia is not symmetric";
    return r;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(I);
  Vec3 e = es.eigenvalues();  // ascending
  const double s = std::max(e(2), mass * 1e-6), tol = eps * s;
  auto num = [](double x) { char b[32]; std::snprintf(b, sizeof b, "%.3g", x); return std::string(b); };
  if (e(0) < -tol) {
    r.error = "inertia is not positive definite (smallest principal moment " + num(e(0)) + " < -" + num(eps) +
              " x scale " + num(s) + ")";
    return r;
  }
  if (e(0) + e(1) < e(2) - tol) {
    r.error = "principal moments violate the triangle inequality (" + num(e(0)) + " + " + num(e(1)) + " < " +
              num(e(2)) + ", beyond the tolerance " + num(eps) + " x scale)";
    return r;
  }
  const Vec3 e0 = e;
  for (int k = 0; k < 3; ++k) e(k) = std::max(e(k), 0.0);
  if (e(0) + e(1) < e(2)) e(2) = e(0) + e(1);
  if (e == e0) return r;
  r.fixed = "principal moments [" + num(e0(0)) + ", " + num(e0(1)) + ", " + num(e0(2)) + "] clamped to [" +
            num(e(0)) + ", " + num(e(1)) + ", " + num(e(2)) + "] (rounding within the tolerance)";
  r.I = es.eigenvectors() * e.asDiagonal() * es.eigenvectors().transpose();
  return r;
}

/// Checks that a rotational inertia about the CoM is physical: finite, symmetric, positive definite and
/// satisfying the triangle inequalities of its principal moments. Returns an empty string if valid.
inline std::string checkRotationalInertia(const Mat3& I) {
  if (!I.allFinite()) return "inertia has a non-finite entry";
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + I.cwiseAbs().maxCoeff()))
    return "inertia is not symmetric";
  const Eigen::SelfAdjointEigenSolver<Mat3> es(I, Eigen::EigenvaluesOnly);
  const Vec3 e = es.eigenvalues();  // ascending
  if (!(e(0) > 0.0)) return "inertia is not positive definite (smallest principal moment " + std::to_string(e(0)) + ")";
  const double tol = 1e-9 * e(2);
  if (e(0) + e(1) < e(2) - tol)
    return "principal moments violate the triangle inequality (" + std::to_string(e(0)) + " + " +
           std::to_string(e(1)) + " < " + std::to_string(e(2)) + ")";
  return {};
}

class ModelBuilder {
 public:
  /// `source` names the description in every error message (a file path, usually).
  explicit ModelBuilder(std::string source, std::string robotName = "robot")
      : source_(std::move(source)), name_(std::move(robotName)) {}

  void addLink(LinkSpec l) { links_.push_back(std::move(l)); }
  void addJoint(JointSpec j) { joints_.push_back(std::move(j)); }
  /// eps of the inertia tolerance (see the top of this file).
  void setInertiaTolerance(double eps) { eps_ = eps; }
  void setMimicPolicy(MimicPolicy p) { mimic_ = p; }
  /// The warnings of the last build(), in the order found.
  const std::vector<DescriptionWarning>& warnings() const { return warnings_; }

  /// Builds the model. `rootLink` empty = the unique link without a parent joint. The phases, in order:
  /// check the links, check the joints and link them into a tree, find the root, walk the tree into bodies
  /// (merging fixed joints), check the bodies' inertias, number the coordinates, set the limits.
  Model build(JointType root = JointType::FreeFlyer, const std::string& rootLink = "") {
    warnings_.clear();
    if (root != JointType::FreeFlyer && root != JointType::Fixed)
      fail("root joint must be a free flyer or fixed");
    if (links_.empty()) fail("the robot has no links");
    const std::map<std::string, int> linkIdx = checkLinks();
    const Tree tree = checkJoints(linkIdx);
    checkDepth(tree, linkIdx);
    const int rootIdx = findRoot(linkIdx, tree, rootLink);
    Model m;
    m.name = name_;
    m.rootJoint = root;
    Walker walker{*this, m, tree, linkIdx, std::vector<bool>(links_.size(), false), {}, {}};
    walker.newBody(kInvalidIndex, links_[rootIdx].name, "root_joint", root, SE3::Identity(), Vec3::Zero(), nullptr);
    walker.visit(rootIdx, 0, SE3::Identity());
    for (int i = 0; i < static_cast<int>(links_.size()); ++i)
      if (!walker.visited[i])
        fail("link '" + links_[i].name + "' is not connected to root link '" + links_[rootIdx].name +
             "' (a kinematic loop or a detached part)");
    m.nbodies = static_cast<int>(m.parent.size());
    checkBodyInertias(m, walker.bodyJoint);
    assignCoordinates(m);
    setLimits(m, walker.bodyJoint);
    m.motors.assign(m.nbodies, MotorData{});
    m.classifyJoints();
    return m;
  }

 private:
  /// The joints as a tree over link indices.
  struct Tree {
    std::vector<int> parentJoint;               ///< per link: the joint above it, -1 for none
    std::vector<std::vector<int>> childJoints;  ///< per link: the joints below it, declaration order
  };

  /// Depth-first pre-order walk in declaration order, merging fixed joints: every subtree gets contiguous
  /// body and velocity indices. Appends the bodies and link frames to m.
  struct Walker {
    ModelBuilder& b;
    Model& m;
    const Tree& tree;
    const std::map<std::string, int>& linkIdx;
    std::vector<bool> visited;                  ///< per link
    std::vector<std::vector<int>> bodyLinks;    ///< per body: the links merged in it
    std::vector<const JointSpec*> bodyJoint;    ///< per body: the joint spec above it (nullptr: the root)

    Index newBody(Index parent, const std::string& linkName, const std::string& jointName, JointType t,
                  const SE3& placement, const Vec3& axis, const JointSpec* spec) {
      m.parent.push_back(parent);
      m.jointType.push_back(t);
      m.jointPlacement.push_back(placement);
      m.jointAxis.push_back(axis);
      m.bodyNames.push_back(linkName);
      m.jointNames.push_back(jointName);
      m.inertia.push_back(Inertia::Zero());
      bodyLinks.emplace_back();
      bodyJoint.push_back(spec);
      return static_cast<Index>(m.parent.size() - 1);
    }
    /// Mass of the link and every link below it (the part reachable from the root is a tree).
    double subtreeMass(int link) const {
      double mass = b.effective_[link] ? b.effective_[link]->mass : 0.0;
      for (int j : tree.childJoints[link]) mass += subtreeMass(linkIdx.at(b.joints_[j].child));
      return mass;
    }
    /// The inertia at q = 0 of the link and every link below it, in the link's frame; none when a joint
    /// below it moves (only fixed joints and held ones, massless or inertialess about their axes, keep it
    /// rigid, with one inertia about an axis at every configuration). One pass: each level sums its
    /// children's results, so a chain costs its length.
    std::optional<Inertia> rigidSubtreeInertia(int link) const {
      Inertia I = b.effective_[link] ? *b.effective_[link] : Inertia::Zero();
      for (int j : tree.childJoints[link]) {
        const JointSpec& cj = b.joints_[j];
        const std::optional<Inertia> c = rigidSubtreeInertia(linkIdx.at(cj.child));
        if (!c) return std::nullopt;
        if (cj.type != JointSpecType::Fixed && c->mass > 0.0 && !noMomentAboutAxis(cj, *c)) return std::nullopt;
        I = I + c->transformed(cj.origin);
      }
      return I;
    }
    /// A revolute or continuous joint about whose axis the child's subtree inertia (in the child's frame,
    /// the joint's) has no moment: 1e-12 kg m^2 is a gram at 30 micrometres, no real part is that small.
    static bool noMomentAboutAxis(const JointSpec& js, const Inertia& child) {
      if (js.type == JointSpecType::Prismatic) return false;
      const Vec3 a = js.axis.normalized();
      return !(a.dot(child.inertiaAtOrigin() * a) > 1e-12);
    }
    /// A revolute joint whose rigid subtree has mass but no moment of inertia about the joint's axis (point
    /// masses on it): the joint's diagonal of M is zero, so ABA divides by zero and M is singular.
    bool inertialessAboutAxis(const JointSpec& js, int child) const {
      const std::optional<Inertia> I = rigidSubtreeInertia(child);
      return I && noMomentAboutAxis(js, *I);
    }
    void visit(int link, Index body, const SE3& inBody) {
      visited[link] = true;
      bodyLinks[body].push_back(link);
      const auto& L = b.links_[link];
      m.frames.push_back({L.name, body, inBody, FrameType::Link});
      if (b.effective_[link]) m.inertia[body] = m.inertia[body] + b.effective_[link]->transformed(inBody);
      for (int j : tree.childJoints[link]) {
        const JointSpec& js = b.joints_[j];
        const int child = linkIdx.at(js.child);
        const SE3 X = inBody * js.origin;
        if (js.type == JointSpecType::Fixed) {
          visit(child, body, X);
          continue;
        }
        if (!(subtreeMass(child) > 0.0)) {  // a massless moving leaf: held fixed at q = 0
          b.warn("massless_moving_leaf", "joint '" + js.name + "'",
                 "moves link '" + js.child + "' whose subtree has no mass: held fixed at q = 0 (no coordinate; "
                 "a zero row of the mass matrix otherwise)");
          visit(child, body, X);
          continue;
        }
        if (inertialessAboutAxis(js, child)) {  // the same rule: no coordinate that nothing resists
          b.warn("inertialess_moving_leaf", "joint '" + js.name + "'",
                 "moves link '" + js.child + "' whose subtree (" + std::to_string(subtreeMass(child)) +
                 " kg, rigid) has no moment of inertia about the joint's axis: held fixed at q = 0 (no "
                 "coordinate; a zero row of the mass matrix otherwise)");
          visit(child, body, X);
          continue;
        }
        const JointType t = js.type == JointSpecType::Prismatic ? JointType::Prismatic : JointType::Revolute;
        const Index nb = newBody(body, js.child, js.name, t, X, js.axis.normalized(), &js);
        // A URDF rpy of 0 gives an exact identity; keep near-identity rotations exact too.
        if ((m.jointPlacement[nb].R - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-15)
          m.jointPlacement[nb].R.setIdentity();
        visit(child, nb, SE3::Identity());
      }
    }
  };

  /// Names present and unique, inertias physical (within the tolerance: effective_ holds the accepted
  /// ones, empty for massless links). Returns the link index by name.
  std::map<std::string, int> checkLinks() {
    std::map<std::string, int> linkIdx;
    effective_.assign(links_.size(), std::nullopt);
    for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
      const auto& l = links_[i];
      if (l.name.empty()) fail("a link has no name");
      if (!linkIdx.emplace(l.name, i).second) fail("link '" + l.name + "' is defined twice");
      if (l.inertia) effective_[i] = checkLinkInertia(l);
    }
    return linkIdx;
  }

  /// Names unique, links known, one parent per link; origins, axes and limits valid.
  Tree checkJoints(const std::map<std::string, int>& linkIdx) {
    std::map<std::string, int> jointIdx;
    Tree t{std::vector<int>(links_.size(), -1), std::vector<std::vector<int>>(links_.size())};
    for (int j = 0; j < static_cast<int>(joints_.size()); ++j) {
      const auto& js = joints_[j];
      const std::string where = "joint '" + js.name + "'";
      if (js.name.empty()) fail("a joint has no name");
      if (!jointIdx.emplace(js.name, j).second) fail(where + " is defined twice");
      auto p = linkIdx.find(js.parent);
      if (p == linkIdx.end()) fail(where + ": unknown parent link '" + js.parent + "'");
      auto c = linkIdx.find(js.child);
      if (c == linkIdx.end()) fail(where + ": unknown child link '" + js.child + "'");
      if (p->second == c->second) fail(where + ": link '" + js.child + "' is its own parent (a loop)");
      if (t.parentJoint[c->second] != -1)
        fail(where + ": link '" + js.child + "' already has parent joint '" + joints_[t.parentJoint[c->second]].name +
             "' (a kinematic loop; only trees are supported)");
      t.parentJoint[c->second] = j;
      t.childJoints[p->second].push_back(j);
      checkJointValues(js, where);
    }
    return t;
  }

  void checkJointValues(const JointSpec& js, const std::string& where) {
    if (!js.origin.R.allFinite() || !js.origin.p.allFinite()) fail(where + ": origin is not finite");
    if (js.type == JointSpecType::Fixed) return;  // a <mimic> or <limit> of a fixed joint means nothing
    checkMimic(js, where);
    if (!js.axis.allFinite() || js.axis.norm() < 1e-9) fail(where + ": axis is zero or not finite");
    if (std::isnan(js.lower) || std::isnan(js.upper) || std::isnan(js.velocity) || std::isnan(js.effort))
      fail(where + ": a limit is NaN");
    if (js.type != JointSpecType::Continuous && js.lower > js.upper)
      fail(where + ": lower limit " + std::to_string(js.lower) + " > upper limit " + std::to_string(js.upper));
    if (js.velocity < 0.0 || js.effort < 0.0) fail(where + ": negative velocity or effort limit");
    if (std::isinf(js.velocity) || std::isinf(js.effort))
      warn("joint_without_limits", where, std::string("has no ") + (std::isinf(js.effort) ? "effort" : "velocity") +
           " limit (<limit> missing or 0): unbounded");
  }

  /// A mimic joint must follow a moving joint of the description; it becomes a joint of its own.
  void checkMimic(const JointSpec& js, const std::string& where) {
    if (js.mimic.empty()) return;
    const JointSpec* src = nullptr;
    for (const auto& o : joints_)
      if (o.name == js.mimic) src = &o;
    if (!src) fail(where + ": <mimic> names unknown joint '" + js.mimic + "'");
    if (src->type == JointSpecType::Fixed) fail(where + ": <mimic> names fixed joint '" + js.mimic + "'");
    if (!std::isfinite(js.mimicMultiplier) || !std::isfinite(js.mimicOffset))
      fail(where + ": <mimic> multiplier or offset is not finite");
    if (mimic_ == MimicPolicy::Follow)
      fail(where + ": mimics '" + js.mimic + "': the mimic policy 'follow' is not implemented (use 'independent')");
    warn("mimic_independent", where, "mimics '" + js.mimic + "' in the URDF; loaded as an independent joint "
         "with a coordinate of its own (mimic policy 'independent': the coupling is not modelled)");
  }

  /// The walk into bodies recurses once per level of the tree: a chain deeper than kMaxTreeDepth links is
  /// refused here, before its recursion could overflow the stack (a humanoid is about 10 deep). Iterative,
  /// each link visited once: a walk up marks its path, and one that closes on itself (a loop, no root above
  /// it; build() reports it) marks its links as such, so no later walk climbs it again.
  static constexpr int kMaxTreeDepth = 1000;
  void checkDepth(const Tree& tree, const std::map<std::string, int>& linkIdx) const {
    constexpr int kUnknown = -1, kOnPath = -2, kInLoop = -3;
    const int n = static_cast<int>(links_.size());
    std::vector<int> depth(n, kUnknown), path;
    for (int i = 0; i < n; ++i) {
      path.clear();
      int l = i;
      while (l >= 0 && depth[l] == kUnknown) {
        depth[l] = kOnPath;
        path.push_back(l);
        const int pj = tree.parentJoint[l];
        l = pj < 0 ? -1 : linkIdx.at(joints_[pj].parent);
      }
      if (l >= 0 && depth[l] < 0) {  // closed on this path (a loop) or reached one
        for (int p : path) depth[p] = kInLoop;
        continue;
      }
      int d = l < 0 ? 0 : depth[l] + 1;
      for (auto it = path.rbegin(); it != path.rend(); ++it) depth[*it] = d++;
      if (d - 1 > kMaxTreeDepth)
        fail("link '" + links_[i].name + "' is " + std::to_string(d - 1) + " joints below its root: at most " +
             std::to_string(kMaxTreeDepth) + " (the walk into bodies recurses once per level)");
    }
  }

  /// The given root link (which must have no parent joint), else the unique link without one.
  int findRoot(const std::map<std::string, int>& linkIdx, const Tree& tree, const std::string& rootLink) const {
    int rootIdx = -1;
    if (!rootLink.empty()) {
      auto r = linkIdx.find(rootLink);
      if (r == linkIdx.end()) fail("root link '" + rootLink + "' does not exist");
      if (tree.parentJoint[r->second] != -1)
        fail("root link '" + rootLink + "' has parent joint '" + joints_[tree.parentJoint[r->second]].name +
             "' (re-rooting a tree is not supported)");
      rootIdx = r->second;
    }
    for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
      if (tree.parentJoint[i] != -1 || i == rootIdx) continue;
      if (rootIdx == -1 && rootLink.empty()) { rootIdx = i; continue; }
      fail("links '" + links_[rootIdx].name + "' and '" + links_[i].name +
           "' both have no parent joint (the description must be one tree)");
    }
    if (rootIdx == -1) fail("every link has a parent joint: the description is a loop, not a tree");
    return rootIdx;
  }

  /// A moving body may be massless when its subtree carries mass (its composite inertia is what the
  /// algorithms need); a fixed root may be massless (it never moves); a robot must have some mass.
  void checkBodyInertias(const Model& m, const std::vector<const JointSpec*>& bodyJoint) {
    double total = 0.0;
    for (Index b = 0; b < m.nbodies; ++b) total += m.inertia[b].mass;
    if (!(total > 0.0) && m.rootJoint == JointType::FreeFlyer)
      fail("no link has mass: a free-flying robot's dynamics is undefined");
    for (Index b = 0; b < m.nbodies; ++b) {
      if (b == 0 && m.rootJoint == JointType::Fixed) continue;
      const std::string where = "link '" + m.bodyNames[b] + "'";
      if (!(m.inertia[b].mass > 0.0)) {
        warn("massless_moving_body", where, std::string("moves with ") +
             (bodyJoint[b] ? "joint '" + bodyJoint[b]->name + "'" : "the free-flying root") +
             " but has no mass (nor the links fixed to it); accepted: its subtree carries the mass");
        continue;
      }
      const InertiaAcceptance a = acceptRotationalInertia(m.inertia[b].Ic, m.inertia[b].mass, eps_);
      if (!a.error.empty()) fail(where + " (with the links fixed to it): " + a.error);
    }
  }

  /// idxQ, idxV, jointNv, nq, nv, subtreeEnd and the actuated joints.
  static void assignCoordinates(Model& m) {
    int iq = 0, iv = 0;
    for (Index b = 0; b < m.nbodies; ++b) {
      m.idxQ.push_back(iq);
      m.idxV.push_back(iv);
      int nq = 0, nv = 0;
      switch (m.jointType[b]) {
        case JointType::FreeFlyer: nq = 7; nv = 6; break;
        case JointType::Fixed: break;
        case JointType::Revolute:
        case JointType::Prismatic: nq = 1; nv = 1; break;
      }
      m.jointNv.push_back(nv);
      if (m.isActuated(b)) m.actuated.push_back(b);
      iq += nq;
      iv += nv;
    }
    m.nq = iq;
    m.nv = iv;
    m.subtreeEnd.assign(m.nbodies, 0);
    for (Index b = m.nbodies - 1; b >= 0; --b) {
      if (m.subtreeEnd[b] == 0) m.subtreeEnd[b] = b + 1;
      if (b > 0) m.subtreeEnd[m.parent[b]] = std::max(m.subtreeEnd[m.parent[b]], m.subtreeEnd[b]);
    }
  }

  /// Position, velocity and effort limits from the joint specs (unbounded where they give none).
  static void setLimits(Model& m, const std::vector<const JointSpec*>& bodyJoint) {
    const double inf = std::numeric_limits<double>::infinity();
    m.lowerPositionLimit = VecX::Constant(m.nq, -inf);
    m.upperPositionLimit = VecX::Constant(m.nq, inf);
    m.velocityLimit = VecX::Constant(m.nv, inf);
    m.effortLimit = VecX::Constant(m.nv, inf);
    if (m.rootJoint == JointType::FreeFlyer) {  // quaternion coordinates are bounded by normalization
      m.lowerPositionLimit.segment<4>(3).setConstant(-1.0);
      m.upperPositionLimit.segment<4>(3).setConstant(1.0);
    }
    for (Index b = 1; b < m.nbodies; ++b) {
      const JointSpec& js = *bodyJoint[b];
      if (js.type != JointSpecType::Continuous) {
        m.lowerPositionLimit(m.idxQ[b]) = js.lower;
        m.upperPositionLimit(m.idxQ[b]) = js.upper;
      }
      m.velocityLimit(m.idxV[b]) = js.velocity;
      m.effortLimit(m.idxV[b]) = js.effort;
    }
  }

  [[noreturn]] void fail(const std::string& what) const { throw ModelError(source_ + ": " + what); }
  void warn(const std::string& code, const std::string& element, const std::string& reason) {
    warnings_.push_back({code, element, source_ + ": " + element + ": " + reason});
  }

  /// The link's inertia as the model uses it: empty for a massless link (mass 0; its rotational inertia is
  /// dropped), the rounding of its principal moments clamped; negative or NaN mass and inertias outside the
  /// tolerance are errors.
  std::optional<Inertia> checkLinkInertia(const LinkSpec& l) {
    const Inertia& I = *l.inertia;
    const std::string where = "link '" + l.name + "' <inertial>";
    if (!std::isfinite(I.mass)) fail(where + ": mass is not finite");
    if (I.mass < 0.0) fail(where + ": mass " + std::to_string(I.mass) + " is negative");
    if (!I.com.allFinite()) fail(where + ": origin is not finite");
    if (I.mass == 0.0) {
      if (!I.Ic.allFinite()) fail(where + ": inertia has a non-finite entry");
      if (I.Ic.cwiseAbs().maxCoeff() > 1e-12)  // below 1e-12 kg m^2: rounding of a zero inertia, dropped silently
        warn("inertia_without_mass", where, "mass 0 with a non-zero rotational inertia: physically inconsistent; "
             "the link is taken as a massless frame (its inertia dropped)");
      return std::nullopt;
    }
    const InertiaAcceptance a = acceptRotationalInertia(I.Ic, I.mass, eps_);
    if (!a.error.empty()) fail(where + ": " + a.error);
    if (!a.fixed.empty()) warn("inertia_fixed_up", where, a.fixed);
    return Inertia(I.mass, I.com, a.I);
  }

  std::string source_, name_;
  std::vector<LinkSpec> links_;
  std::vector<JointSpec> joints_;
  double eps_ = 1e-6;
  MimicPolicy mimic_ = MimicPolicy::Independent;
  std::vector<std::optional<Inertia>> effective_;  ///< per link, set by checkLinks
  std::vector<DescriptionWarning> warnings_;
};

}  // namespace dmc
