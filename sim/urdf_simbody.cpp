#include "urdf_simbody.hpp"

#include <dmc/errors.hpp>
#include <dmc/model_builder.hpp>
#include <dmc/urdf.hpp>

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dmc::sim {
namespace {

SimTK::Transform toTransform(const ::urdf::Pose& p) {
  const SimTK::Quaternion q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return {SimTK::Rotation(q), SimTK::Vec3(p.position.x, p.position.y, p.position.z)};
}

// The loader's tolerance, applied to each link (docs/robot-description.md): a link with mass 0 (or no
// <inertial>) is massless, its rotational inertia dropped; the rounding of principal moments is clamped by
// the same function the loader uses (dmc::acceptRotationalInertia; the loader has already rejected what
// lies outside the tolerance).
SimTK::Body::Rigid bodyOf(const ::urdf::Link& l) {
  if (!l.inertial || !(l.inertial->mass > 0.0))
    return SimTK::Body::Rigid(SimTK::MassProperties(0, SimTK::Vec3(0), SimTK::Inertia(0)));
  const auto& in = *l.inertial;
  const SimTK::Transform X = toTransform(in.origin);  // inertial frame in the link frame
  const SimTK::Mat33 Iin(in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz);
  SimTK::Mat33 Ic = X.R() * Iin * ~X.R();  // about the CoM, link axes
  Mat3 I;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) I(i, j) = Ic(i, j);
  const Mat3 accepted = acceptRotationalInertia(I, in.mass, std::numeric_limits<double>::infinity()).I;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Ic(i, j) = accepted(i, j);
  const SimTK::Inertia Io = SimTK::Inertia(Ic).shiftFromMassCenter(X.p(), in.mass);
  return SimTK::Body::Rigid(SimTK::MassProperties(in.mass, X.p(), Io));
}

// Frame whose `axisIndex` axis (z for Pin, x for Slider) points along a.
SimTK::Rotation alignAxis(const ::urdf::Vector3& a, SimTK::CoordinateAxis which) {
  const SimTK::UnitVec3 u(SimTK::Vec3(a.x, a.y, a.z));
  return SimTK::Rotation(u, which);
}

/// Mass of the link and every link below it: a moving joint that moves no mass is welded at q = 0, as the
/// loader holds it fixed (massless_moving_leaf).
double subtreeMass(const ::urdf::ModelInterface& u, const ::urdf::Link& l) {
  double m = l.inertial && l.inertial->mass > 0.0 ? l.inertial->mass : 0.0;
  for (const auto& j : l.child_joints) m += subtreeMass(u, *u.getLink(j->child_link_name));
  return m;
}

/// The link's subtree's mass properties in the link's frame (at q = 0; Simbody's inertia about that frame's
/// origin), or false when a joint that moves lies below it (its inertia then depends on the configuration).
bool rigidSubtreeMassProperties(const ::urdf::ModelInterface& u, const ::urdf::Link& l, SimTK::MassProperties& out);

/// A pin whose child subtree `mp` (in the child's frame, the joint's) has no moment about its axis: 1e-12
/// kg m^2, the loader's bound.
bool noMomentAboutAxis(const ::urdf::Joint& j, const SimTK::MassProperties& mp) {
  if (j.type != ::urdf::Joint::REVOLUTE && j.type != ::urdf::Joint::CONTINUOUS) return false;
  const SimTK::Vec3 a = SimTK::UnitVec3(SimTK::Vec3(j.axis.x, j.axis.y, j.axis.z)).asVec3();
  return !(SimTK::dot(a, mp.getInertia() * a) > 1e-12);
}

/// A revolute joint that moves a rigid subtree with mass but no moment about its axis (point masses on
/// it) is welded at q = 0, as the loader holds it fixed (inertialess_moving_leaf): a pin nothing resists
/// is a singular mass matrix.
bool inertialessAboutAxis(const ::urdf::ModelInterface& u, const ::urdf::Joint& j, const ::urdf::Link& child) {
  SimTK::MassProperties mp;
  return rigidSubtreeMassProperties(u, child, mp) && noMomentAboutAxis(j, mp);
}

/// A fixed joint, or a moving one welded at q = 0 (it moves no mass, or no moment about its axis).
bool welded(const ::urdf::ModelInterface& u, const ::urdf::Joint& j, const ::urdf::Link& child) {
  return j.type == ::urdf::Joint::FIXED || !(subtreeMass(u, child) > 0.0) || inertialessAboutAxis(u, j, child);
}

}  // namespace

SimTK::MassProperties sumMassProperties(const SimTK::MassProperties& a, const SimTK::MassProperties& b) {
  const double m = a.getMass() + b.getMass();
  if (!(b.getMass() > 0.0)) return a;
  const SimTK::Vec3 c = (a.getMass() * a.getMassCenter() + b.getMass() * b.getMassCenter()) / m;
  return SimTK::MassProperties(m, c, a.getInertia() + b.getInertia());
}

namespace {
bool rigidSubtreeMassProperties(const ::urdf::ModelInterface& u, const ::urdf::Link& l, SimTK::MassProperties& out) {
  out = bodyOf(l).getDefaultRigidBodyMassProperties();
  for (const auto& j : l.child_joints) {
    SimTK::MassProperties c;
    // The child's subtree first, then whether its joint moves (welded ones do not): each level once.
    if (!rigidSubtreeMassProperties(u, *u.getLink(j->child_link_name), c)) return false;
    if (j->type != ::urdf::Joint::FIXED && c.getMass() > 0.0 && !noMomentAboutAxis(*j, c)) return false;
    // The child's frame is the joint's: X_LC is the joint origin; expressed in L with X_CL.
    out = sumMassProperties(out, c.calcTransformedMassProps(~toTransform(j->parent_to_joint_origin_transform)));
  }
  return true;
}
}  // namespace

UrdfDocument UrdfDocument::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DescriptionError(path + ": cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return UrdfDocument{path, ss.str()};
}

std::unique_ptr<SimbodyTree> buildSimbodyTree(const UrdfDocument& urdfDoc, bool freeRoot, const SimTK::Vec3& g,
                                              bool realize, bool mergeFixed) {
  const ::urdf::ModelInterfaceSharedPtr u = ::urdf::parseURDF(dmc::urdf::parsableUrdfText(urdfDoc.xml, "robot"));
  if (!u || !u->getRoot()) throw DescriptionError(urdfDoc.path + ": not a valid URDF");

  auto t = std::make_unique<SimbodyTree>();
  t->freeRoot = freeRoot;
  t->gravity = std::make_unique<SimTK::Force::Gravity>(t->forces, t->matter, g);
  const ::urdf::LinkConstSharedPtr root = u->getRoot();
  t->rootLink = root->name;
  SimTK::MobilizedBody& ground = t->matter.Ground();
  SimTK::MobilizedBodyIndex rootIdx;
  const SimTK::Body::Rigid rootBody = bodyOf(*root);
  if (freeRoot) {
    SimTK::MobilizedBody::Free m(ground, SimTK::Transform(), rootBody, SimTK::Transform());
    rootIdx = m.getMobilizedBodyIndex();
  } else {
    SimTK::MobilizedBody::Weld m(ground, SimTK::Transform(), rootBody, SimTK::Transform());
    rootIdx = m.getMobilizedBodyIndex();
  }
  t->root = rootIdx;
  t->linkBody[root->name] = rootIdx;
  t->linkFrame[root->name] = SimTK::Transform();
  t->linkMass[root->name] = rootBody.getDefaultRigidBodyMassProperties();

  std::function<void(const ::urdf::Link&)> visit = [&](const ::urdf::Link& l) {
    SimTK::MobilizedBody& parent = t->matter.updMobilizedBody(t->linkBody.at(l.name));
    for (const auto& j : l.child_joints) {
      const ::urdf::LinkConstSharedPtr child = u->getLink(j->child_link_name);
      // The joint frame in the parent's body (the parent link's own frame unless it was merged).
      const SimTK::Transform X_PJ = t->linkFrame.at(l.name) * toTransform(j->parent_to_joint_origin_transform);
      const SimTK::Body::Rigid body = bodyOf(*child);
      t->linkMass[child->name] = body.getDefaultRigidBodyMassProperties();
      SimTK::MobilizedBodyIndex idx;
      const bool heldFixed = j->type != ::urdf::Joint::FIXED && welded(*u, *j, *child);
      const bool fixed = heldFixed || j->type == ::urdf::Joint::FIXED;
      t->linkFrame[child->name] = fixed && mergeFixed ? X_PJ : SimTK::Transform();
      if (fixed && mergeFixed) {
        // Merged: the child's mass joins the parent's body (measured about its origin, in its axes).
        parent.setDefaultMassProperties(
            sumMassProperties(parent.getDefaultMassProperties(), t->linkMass[child->name].calcTransformedMassProps(~X_PJ)));
        t->linkBody[child->name] = parent.getMobilizedBodyIndex();
        visit(*child);
        continue;
      }
      switch (heldFixed ? ::urdf::Joint::FIXED : j->type) {
        case ::urdf::Joint::FIXED: {
          SimTK::MobilizedBody::Weld m(parent, X_PJ, body, SimTK::Transform());
          idx = m.getMobilizedBodyIndex();
          break;
        }
        case ::urdf::Joint::REVOLUTE:
        case ::urdf::Joint::CONTINUOUS: {
          const SimTK::Rotation Ra = alignAxis(j->axis, SimTK::ZAxis);
          SimTK::MobilizedBody::Pin m(parent, X_PJ * SimTK::Transform(Ra), body, SimTK::Transform(Ra));
          idx = m.getMobilizedBodyIndex();
          t->jointBody[j->name] = idx;
          break;
        }
        case ::urdf::Joint::PRISMATIC: {
          const SimTK::Rotation Ra = alignAxis(j->axis, SimTK::XAxis);
          SimTK::MobilizedBody::Slider m(parent, X_PJ * SimTK::Transform(Ra), body, SimTK::Transform(Ra));
          idx = m.getMobilizedBodyIndex();
          t->jointBody[j->name] = idx;
          break;
        }
        default:
          throw DescriptionError(urdfDoc.path + ": joint '" + j->name + "': type not supported by the Simbody plant");
      }
      t->linkBody[child->name] = idx;
      visit(*child);
    }
  };
  visit(*root);
  if (realize) t->system.realizeTopology();
  return t;
}

}  // namespace dmc::sim
