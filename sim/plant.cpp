#include "plant.hpp"

#include <stdexcept>

namespace dmc::sim {
namespace {


SimTK::ContactMaterial material(const ContactMaterialParams& p) {
  return SimTK::ContactMaterial(p.stiffness, p.dissipation, p.staticFriction, p.dynamicFriction, p.viscousFriction);
}

}  // namespace

Plant::Plant(const Model& model, const std::string& urdfPath, const SceneParams& scene, double mechanicalStep,
             bool reflectedRotorInertia)
    : model_(model), h_(mechanicalStep) {
  if (!(mechanicalStep > 0.0)) throw std::invalid_argument("Plant: the mechanical step must be > 0");
  std::map<std::string, double> armature;
  if (reflectedRotorInertia)
    for (Index b = 1; b < model.nbodies; ++b)
      if (model.motors[b].present) armature[model.jointNames[b]] = model.motors[b].reflectedInertia();
  tree_ = buildSimbodyTree(urdfPath, model.hasFreeFlyer(), toSim(model.gravity), /*realize=*/false, armature);
  tracker_ = std::make_unique<SimTK::ContactTrackerSubsystem>(tree_->system);
  contact_ = std::make_unique<SimTK::CompliantContactSubsystem>(tree_->system, *tracker_);
  contact_->setTransitionVelocity(scene.transitionVelocity);
  torques_ = std::make_unique<SimTK::Force::DiscreteForces>(tree_->forces, tree_->matter);
  attachContactGeometry(scene);
  tree_->system.realizeTopology();
  map_ = std::make_unique<StateMap>(model_, *tree_);
  // Third-order Runge-Kutta at a fixed step: three force evaluations per step, no error control (the
  // co-simulation's electrical and firmware loops need a deterministic, fixed mechanical grid).
  integ_ = std::make_unique<SimTK::RungeKutta3Integrator>(tree_->system);
  integ_->setFixedStepSize(h_);
  SimTK::State s = tree_->system.getDefaultState();
  integ_->initialize(s);
  for (std::size_t k = 0; k < surfaceIndex_.size(); ++k)
    surfaceIndex_[k] = tracker_->getContactSurfaceIndex(SimTK::MobilizedBodyIndex(surfaceMobod_[k]), surfaceOrdinal_[k]);
  mobilityForces_ = SimTK::Vector(s.getNU(), 0.0);
  truth_.assign(model_.contacts.size() + 1, ContactTruth{});
}

void Plant::attachContactGeometry(const SceneParams& scene) {
  const SimTK::ContactCliqueId robot = SimTK::ContactSurface::createNewContactClique();  // no self-contact
  const SimTK::ContactMaterial robotMat = material(scene.robotMaterial);
  for (const ContactSphere& sp : model_.contactSpheres) {
    const SimTK::MobilizedBodyIndex mi = tree_->linkBody.at(model_.bodyNames[sp.body]);
    SimTK::MobilizedBody& mb = tree_->matter.updMobilizedBody(mi);
    SimTK::ContactSurface surf(SimTK::ContactGeometry::Sphere(sp.radius), robotMat);
    surf.joinClique(robot);
    const int ordinal = mb.updBody().addContactSurface(SimTK::Transform(toSim(sp.center)), surf);
    int group = static_cast<int>(model_.contacts.size());  // "other" unless the body carries a named contact
    for (std::size_t c = 0; c < model_.contacts.size(); ++c)
      if (model_.frames[model_.contacts[c].frame].body == sp.body) group = static_cast<int>(c);
    sphereGroup_.push_back(group);
    surfaceMobod_.push_back(static_cast<int>(mi));
    surfaceOrdinal_.push_back(ordinal);
  }
  surfaceIndex_.resize(sphereGroup_.size());
  const SimTK::ContactMaterial envMat = material(scene.environmentMaterial);
  SimTK::Body& ground = tree_->matter.updGround().updBody();
  if (scene.ground) {
    // Simbody's half-space is x >= 0 with outward normal -x; rotate it so the solid is z <= groundHeight.
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis),
                                              SimTK::Vec3(0, 0, scene.groundHeight)),
                             SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), envMat));
  }
  if (scene.table.enabled) {
    // Simbody 3.7 has no sphere-brick tracker: the table is a triangle mesh of a brick.
    const Vec3 half = scene.table.size / 2.0;
    const int resolution = static_cast<int>(half.maxCoeff() / scene.table.meshEdgeLength + 0.5);
    const SimTK::PolygonalMesh mesh = SimTK::PolygonalMesh::createBrickMesh(toSim(half), resolution);
    const Vec3 centre = scene.table.topCenter - Vec3(0, 0, half.z());
    ground.addContactSurface(SimTK::Transform(toSim(centre)),
                             SimTK::ContactSurface(SimTK::ContactGeometry::TriangleMesh(mesh), envMat,
                                                   scene.table.layerThickness));
  }
}

const SimTK::State& Plant::state() const { return integ_->getState(); }
double Plant::time() const { return integ_->getTime(); }

void Plant::setState(const VecX& q, const VecX& v, double t) {
  SimTK::State s = integ_->getState();
  map_->toSimbody(q, v, s);
  s.setTime(t);
  torques_->setAllMobilityForces(s, mobilityForces_);
  integ_->initialize(s);
  truthTime_ = -1.0;
}

void Plant::getState(VecX& q, VecX& v) const {
  q.resize(model_.nq);
  v.resize(model_.nv);
  map_->fromSimbody(integ_->getState(), q, v);
}

void Plant::setJointTorques(const VecX& tau) {
  if (tau.size() != model_.numActuated()) throw std::invalid_argument("Plant::setJointTorques: wrong size");
  const SimTK::State& s = integ_->getState();
  for (Index b = 1; b < model_.nbodies; ++b)
    if (model_.jointNv[b] == 1) mobilityForces_[map_->uIndex(b, s)] = tau[model_.idxV[b] - model_.actuatedOffset()];
  torques_->setAllMobilityForces(integ_->updAdvancedState(), mobilityForces_);
  integ_->reinitialize(SimTK::Stage::Dynamics, false);  // a discontinuous change of a discrete force
}

void Plant::lockJoints(bool locked) {
  SimTK::State s = integ_->getState();
  for (Index b = 1; b < model_.nbodies; ++b) {
    if (model_.jointNv[b] != 1) continue;
    if (locked) map_->mobod(b).lock(s, SimTK::Motion::Position);
    else map_->mobod(b).unlock(s);
  }
  integ_->initialize(s);
}

void Plant::advance() {
  const double target = integ_->getTime() + h_;
  // After (re)initialization Simbody first reports the start of a continuous interval without moving.
  for (int tries = 0; integ_->getTime() < target - 1e-12; ++tries) {
    if (tries > 4) throw std::runtime_error("Plant::advance: the integrator does not advance");
    const auto status = integ_->stepTo(target);
    if (status == SimTK::Integrator::EndOfSimulation) throw std::runtime_error("Plant::advance: the integration failed");
  }
}

void Plant::updateContacts() {
  const SimTK::State& s = integ_->getState();
  if (truthTime_ == s.getTime()) return;
  tree_->system.realize(s, SimTK::Stage::Dynamics);
  for (auto& t : truth_) t = ContactTruth{};
  const SimTK::ContactSnapshot& snap = tracker_->getActiveContacts(s);
  const int n = contact_->getNumContactForces(s);
  for (int i = 0; i < n; ++i) {
    const SimTK::ContactForce& f = contact_->getContactForce(s, i);
    const SimTK::Contact& c = snap.getContactById(f.getContactId());
    // Which side is the robot: its spheres are the only surfaces with a group.
    int group = -1;
    double sign = 0.0;
    for (std::size_t k = 0; k < surfaceIndex_.size() && group < 0; ++k) {
      if (surfaceIndex_[k] == c.getSurface2()) { group = sphereGroup_[k]; sign = 1.0; }
      else if (surfaceIndex_[k] == c.getSurface1()) { group = sphereGroup_[k]; sign = -1.0; }
    }
    if (group < 0) continue;
    const Vec3 point = fromSim(f.getContactPoint());
    const Vec3 force = sign * fromSim(f.getForceOnSurface2()[1]);
    const Vec3 pure = sign * fromSim(f.getForceOnSurface2()[0]);
    ContactTruth& t = truth_[group];
    Vec3 origin = Vec3::Zero();
    if (group < static_cast<int>(model_.contacts.size())) {
      const Frame& fr = model_.frames[model_.contacts[group].frame];
      const SimTK::Transform X = tree_->matter.getMobilizedBody(tree_->linkBody.at(model_.bodyNames[fr.body]))
                                     .getBodyTransform(s);
      origin = fromSim(X * toSim(fr.placement.p));
    }
    t.force += force;
    t.moment += pure + (point - origin).cross(force);
    ++t.activePoints;
  }
  truthTime_ = s.getTime();
}

const std::vector<ContactTruth>& Plant::contacts() {
  updateContacts();
  return truth_;
}

Vec3 Plant::totalContactForce() {
  updateContacts();
  Vec3 f = Vec3::Zero();
  for (const auto& t : truth_) f += t.force;
  return f;
}

double Plant::energy() const {
  const SimTK::State& s = integ_->getState();
  tree_->system.realize(s, SimTK::Stage::Dynamics);
  return tree_->system.calcKineticEnergy(s) + tree_->system.calcPotentialEnergy(s);
}

}  // namespace dmc::sim
