// ModelBuilder: turns a link/joint tree description (as a URDF states it) into a Model, validating it.
// Fixed joints are merged into their parent body; bodies are ordered depth-first from the root.
#pragma once

#include <dmc/model.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dmc {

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
};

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

  /// Builds the model. `rootLink` empty = the unique link without a parent joint. The phases, in order:
  /// check the links, check the joints and link them into a tree, find the root, walk the tree into bodies
  /// (merging fixed joints), check the bodies' inertias, number the coordinates, set the limits.
  Model build(JointType root = JointType::FreeFlyer, const std::string& rootLink = "") const {
    if (root != JointType::FreeFlyer && root != JointType::Fixed)
      fail("root joint must be a free flyer or fixed");
    if (links_.empty()) fail("the robot has no links");
    const std::map<std::string, int> linkIdx = checkLinks();
    const Tree tree = checkJoints(linkIdx);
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
    checkBodyInertias(m, walker.bodyLinks);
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
    const ModelBuilder& b;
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
    void visit(int link, Index body, const SE3& inBody) {
      visited[link] = true;
      bodyLinks[body].push_back(link);
      const auto& L = b.links_[link];
      m.frames.push_back({L.name, body, inBody, FrameType::Link});
      if (L.inertia) m.inertia[body] = m.inertia[body] + L.inertia->transformed(inBody);
      for (int j : tree.childJoints[link]) {
        const JointSpec& js = b.joints_[j];
        const int child = linkIdx.at(js.child);
        const SE3 X = inBody * js.origin;
        if (js.type == JointSpecType::Fixed) {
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

  /// Names present and unique, inertias physical. Returns the link index by name.
  std::map<std::string, int> checkLinks() const {
    std::map<std::string, int> linkIdx;
    for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
      const auto& l = links_[i];
      if (l.name.empty()) fail("a link has no name");
      if (!linkIdx.emplace(l.name, i).second) fail("link '" + l.name + "' is defined twice");
      if (l.inertia) checkLinkInertia(l);
    }
    return linkIdx;
  }

  /// Names unique, links known, one parent per link; origins, axes and limits valid.
  Tree checkJoints(const std::map<std::string, int>& linkIdx) const {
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

  void checkJointValues(const JointSpec& js, const std::string& where) const {
    if (!js.origin.R.allFinite() || !js.origin.p.allFinite()) fail(where + ": origin is not finite");
    if (js.type == JointSpecType::Fixed) return;
    if (!js.axis.allFinite() || js.axis.norm() < 1e-9) fail(where + ": axis is zero or not finite");
    if (std::isnan(js.lower) || std::isnan(js.upper) || std::isnan(js.velocity) || std::isnan(js.effort))
      fail(where + ": a limit is NaN");
    if (js.type != JointSpecType::Continuous && js.lower > js.upper)
      fail(where + ": lower limit " + std::to_string(js.lower) + " > upper limit " + std::to_string(js.upper));
    if (js.velocity < 0.0 || js.effort < 0.0) fail(where + ": negative velocity or effort limit");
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

  /// Inertia of every moving body must be physical (a fixed root may be massless: it never moves).
  void checkBodyInertias(const Model& m, const std::vector<std::vector<int>>& bodyLinks) const {
    for (Index b = 0; b < m.nbodies; ++b) {
      if (b == 0 && m.rootJoint == JointType::Fixed) continue;
      bool any = false;
      for (int l : bodyLinks[b]) any = any || links_[l].inertia.has_value();
      const std::string& ln = m.bodyNames[b];
      if (!any)
        fail("link '" + ln + "' has no <inertial>: a link that moves with a joint needs mass and inertia "
             "(massless links are accepted only when fixed to a link that has them)");
      const std::string why = checkRotationalInertia(m.inertia[b].Ic);
      if (!why.empty()) fail("link '" + ln + "' (with the links fixed to it): " + why);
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

  void checkLinkInertia(const LinkSpec& l) const {
    const Inertia& I = *l.inertia;
    const std::string where = "link '" + l.name + "' <inertial>: ";
    if (!std::isfinite(I.mass)) fail(where + "mass is not finite");
    if (!(I.mass > 0.0)) fail(where + "mass " + std::to_string(I.mass) + " is not positive");
    if (!I.com.allFinite()) fail(where + "origin is not finite");
    const std::string why = checkRotationalInertia(I.Ic);
    if (!why.empty()) fail(where + why);
  }

  std::string source_, name_;
  std::vector<LinkSpec> links_;
  std::vector<JointSpec> joints_;
};

}  // namespace dmc
