#include "plant.hpp"

#include <dmc/errors.hpp>
#include <dmc/configuration.hpp>
#include <dmc/crba.hpp>
#include <dmc/jacobian.hpp>
#include <dmc/tree_cholesky.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace dmc::sim {
namespace {


contact::Material lawMaterial(const ContactMaterialParams& p) {
  return {p.stiffness, p.dissipation, p.staticFriction, p.dynamicFriction, p.viscousFriction};
}

SimTK::ContactMaterial material(const contact::Material& m) {
  return SimTK::ContactMaterial(m.stiffness, m.dissipation, m.staticFriction, m.dynamicFriction, m.viscousFriction);
}

ContactSite siteOf(ContactSite::Kind kind, SimTK::MobilizedBodyIndex body, const Vec3& station, double radius,
                   const ContactMaterialParams& m) {
  ContactSite s;
  s.kind = kind;
  s.body = body;
  s.station = station;
  s.radius = radius;
  s.material = lawMaterial(m);
  return s;
}

/// A link's mass properties as dmc's Inertia (link frame, about its CoM) and back.
Inertia toInertia(const SimTK::MassProperties& mp) {
  if (!(mp.getMass() > 0.0)) return Inertia::Zero();
  const SimTK::Mat33 Ic = mp.getInertia().shiftToMassCenter(mp.getMassCenter(), mp.getMass()).toMat33();
  Mat3 I;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) I(i, j) = Ic(i, j);
  return {mp.getMass(), fromSim(mp.getMassCenter()), I};
}

SimTK::MassProperties toMassProperties(const Inertia& in) {
  SimTK::Mat33 Ic;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Ic(i, j) = in.Ic(i, j);
  return {in.mass, toSim(in.com), SimTK::Inertia(Ic).shiftFromMassCenter(toSim(in.com), in.mass)};
}

/// One link's inertia with its error and its payloads (link frame).
Inertia editedLink(const Inertia& nominal, const LinkError& e, const std::vector<Payload>& payloads) {
  Inertia out = nominal;
  if (nominal.mass > 0.0)  // a massless link stays massless
    out = Inertia(e.massScale * nominal.mass, nominal.com + e.comOffset, e.massScale * e.inertiaScale * nominal.Ic);
  for (const Payload& p : payloads) out = out + Inertia(p.mass, p.point, Mat3::Zero());
  return out;
}

}  // namespace

Plant::Plant(const Model& model, const UrdfDocument& urdf, const SceneParams& scene, double mechanicalStep,
             bool reflectedRotorInertia, const PlantErrors& errors)
    : model_(model), h_(mechanicalStep), data_(model), bias_(model), scene_(scene) {
  if (!(mechanicalStep > 0.0)) throw ConfigError("Plant: the mechanical step must be > 0");
  if (contactImplicit(scene.integrator) && scene.contactModel != ContactModel::Analytic)
    throw ConfigError("Plant: the contact-implicit integrators need the analytic contact (the mesh contact gives no damping)");
  scene_.table.topCenter += errors.tableOffset;  // the real table; the controller's belief is `scene`
  // Fixed links merged into their bodies, as the loader merges them: the tree has dmc's bodies.
  tree_ = buildSimbodyTree(urdf, model.hasFreeFlyer(), toSim(model.gravity), /*realize=*/false, scene.mergeFixedLinks);
  applyMassErrors(errors);
  if (scene.contactModel == ContactModel::SimbodyMesh) {
    tracker_ = std::make_unique<SimTK::ContactTrackerSubsystem>(tree_->system);
    contact_ = std::make_unique<SimTK::CompliantContactSubsystem>(tree_->system, *tracker_);
    contact_->setTransitionVelocity(scene.transitionVelocity);
  }
  torques_ = std::make_unique<SimTK::Force::DiscreteForces>(tree_->forces, tree_->matter);
  for (const Disturbance& d : scene.disturbances) {
    const auto it = tree_->linkBody.find(d.link);
    if (it == tree_->linkBody.end()) throw ConfigError("disturbance: the robot has no link '" + d.link + "'");
    if (!(d.duration >= 0.0) || !d.force.allFinite() || !d.point.allFinite())
      throw ConfigError("disturbance on '" + d.link + "': bad force, point or duration");
    disturbanceBody_.push_back(it->second);
    disturbanceStation_.push_back(fromSim(tree_->linkFrame.at(d.link) * toSim(d.point)));
  }
  attachContactGeometry(scene_);
  tree_->system.realizeTopology();
  map_ = std::make_unique<StateMap>(model_, *tree_);
  state_ = tree_->system.getDefaultState();
  tree_->system.realizeModel(state_);
  surfaceIndex_.resize(surfaceOrdinal_.size());
  for (std::size_t k = 0; k < surfaceIndex_.size(); ++k)
    surfaceIndex_[k] = tracker_->getContactSurfaceIndex(sites_[k].body, surfaceOrdinal_[k]);
  mobilityForces_ = SimTK::Vector(state_.getNU(), 0.0);
  armatureU_ = SimTK::Vector(state_.getNU(), 0.0);
  for (Index b = 1; b < model_.nbodies; ++b)
    // An elastic joint's rotor is the co-simulation's own state (Cosim), not inertia on the link.
    if (reflectedRotorInertia && model_.isActuated(b) && model_.motors[b].present &&
        model_.motors[b].reflectedInertia() > 0.0 && !errors.jointError(model_.jointNames[b]).elastic()) {
      actuatedU_.push_back(map_->uIndex(b, state_));
      actuatedV_.push_back(model_.idxV[b]);
      armatureU_[actuatedU_.back()] = model_.motors[b].reflectedInertia();
    }
  findBodyOwners();
  rhs_ = VecX::Zero(model_.nv);
  qd_ = VecX::Zero(model_.nq);
  vd_ = VecX::Zero(model_.nv);
  truth_.assign(model_.contacts.size() + 1, ContactTruth{});
  for (const auto& c : model_.contacts)  // looked up once: the truth runs at every frame
    groupBody_.push_back(tree_->linkBody.at(model_.bodyNames[model_.frames[c.frame].body]));
  sensorWrench_.assign(model_.forceSensors.size(), Vec6::Zero());
  imu_.assign(model_.imus.size(), ImuTruth{});
  imuJacobian_ = Mat6X::Zero(6, model_.nv);
  // The contact-implicit step's scratch, sized once (no allocation in the step).
  dampingPairs_.reserve(3 * sites_.size() + sites_.size() * sites_.size() / 2 + 4);
  bodyDamping_.assign(static_cast<std::size_t>(model_.nbodies), Mat6::Zero());
  dampedBodies_.reserve(static_cast<std::size_t>(model_.nbodies));
  supportColumns_.reserve(static_cast<std::size_t>(model_.nv));
  implicitMatrix_ = implicitFactor_ = MatX::Zero(model_.nv, model_.nv);
  implicitV_ = VecX::Zero(model_.nv);
  setState(neutral(model_), VecX::Zero(model_.nv));
}

/// bodyOwner_: each Simbody body's dmc body. A body that is no dmc body's (a sensor's plate, a welded link)
/// is part of its parent's; Simbody numbers a parent before its children.
void Plant::findBodyOwners() {
  const int nb = tree_->matter.getNumBodies();
  bodyOwner_.assign(static_cast<std::size_t>(nb), kInvalidIndex);
  ownBody_.assign(static_cast<std::size_t>(nb), false);
  for (Index b = 0; b < model_.nbodies; ++b) {
    const auto k = static_cast<std::size_t>(map_->mobod(b).getMobilizedBodyIndex());
    bodyOwner_[k] = b;
    ownBody_[k] = true;
  }
  for (int k = 1; k < nb; ++k) {
    const SimTK::MobilizedBody& mb = tree_->matter.getMobilizedBody(SimTK::MobilizedBodyIndex(k));
    Index& owner = bodyOwner_[static_cast<std::size_t>(k)];
    if (owner == kInvalidIndex) owner = bodyOwner_[static_cast<std::size_t>(mb.getParentMobilizedBody().getMobilizedBodyIndex())];
    const bool pendulum = std::find(pendulum_.begin(), pendulum_.end(), mb.getMobilizedBodyIndex()) != pendulum_.end();
    if (owner == kInvalidIndex && !pendulum)
      throw std::logic_error("Plant: Simbody body " + std::to_string(k) + " is part of no robot body");
  }
  bodyWrench_.assign(static_cast<std::size_t>(model_.nbodies), Force::Zero());
  udotZeroInDmc_ = imuVdot_ = VecX::Zero(model_.nv);
}

/// Builds dyn_ if any link's inertia is edited: each dmc body with an edited link gets the sum of its links'
/// inertias (each its own, edited or not, at its frame's placement in the body: the model's), and so does
/// each Simbody body with an edited link (the sum of the links it holds: one, or a merged dmc body's).
void Plant::applyMassErrors(const PlantErrors& e) {
  auto loadsOn = [&](const std::string& link) {
    std::vector<Payload> loads;
    for (const Payload& p : e.payloads)
      if (p.link == link) loads.push_back(p);
    return loads;
  };
  std::vector<bool> changed(static_cast<std::size_t>(model_.nbodies), false);
  for (const Frame& f : model_.frames)  // an error that changes nothing is not applied
    if (f.type == FrameType::Link && (!e.linkError(f.name).changesNothing() || !loadsOn(f.name).empty()))
      changed[static_cast<std::size_t>(f.body)] = true;
  if (std::find(changed.begin(), changed.end(), true) == changed.end()) return;
  dyn_ = std::make_unique<Model>(model_);
  for (Index b = 0; b < model_.nbodies; ++b)
    if (changed[static_cast<std::size_t>(b)]) dyn_->inertia[b] = Inertia::Zero();
  std::map<SimTK::MobilizedBodyIndex, SimTK::MassProperties> bodyMass;  // about the body origin, its axes
  for (const Frame& f : model_.frames) {
    if (f.type != FrameType::Link || !changed[static_cast<std::size_t>(f.body)]) continue;
    const Inertia link = editedLink(toInertia(tree_->linkMass.at(f.name)), e.linkError(f.name), loadsOn(f.name));
    if (link.mass > 0.0) dyn_->inertia[f.body] = dyn_->inertia[f.body] + link.transformed(f.placement);
    const auto inBody = bodyMass.emplace(tree_->linkBody.at(f.name), SimTK::MassProperties(0, SimTK::Vec3(0), SimTK::Inertia(0)));
    inBody.first->second = sumMassProperties(inBody.first->second,
                                             toMassProperties(link).calcTransformedMassProps(~tree_->linkFrame.at(f.name)));
  }
  for (const auto& [body, mass] : bodyMass) tree_->matter.updMobilizedBody(body).setDefaultMassProperties(mass);
}

void Plant::attachContactGeometry(const SceneParams& scene) {
  if (scene.contactModel == ContactModel::SimbodyMesh) {
    robotClique_ = SimTK::ContactSurface::createNewContactClique();  // no self-contact
    // Ground and table: a clique of their own only so that sensor planes (which join it) ignore them.
    environmentClique_ = SimTK::ContactSurface::createNewContactClique();
  }
  const std::vector<bool> planeOnSensor = sensorsWithPlanes(scene);
  addSensorFrames();
  addRobotSpheres(planeOnSensor);
  addSensorPlanes(scene);
  addPendulums(scene);
  addEnvironment(scene);
}

/// Per force sensor: whether a sensor plane replaces its hand (the planes checked against the robot).
std::vector<bool> Plant::sensorsWithPlanes(const SceneParams& scene) const {
  std::vector<bool> planeOnSensor(model_.forceSensors.size(), false);
  for (const SensorPlane& sp : scene.sensorPlanes) {
    const Index s = model_.findForceSensor(sp.sensor);
    if (s == kInvalidIndex) throw ConfigError("sensor plane: the robot has no force sensor '" + sp.sensor + "'");
    if (!(sp.radius > 0) || !(sp.outward.norm() > 1e-9))
      throw ConfigError("sensor plane on '" + sp.sensor + "': radius and outward must be non-zero");
    planeOnSensor[static_cast<std::size_t>(s)] = true;
  }
  return planeOnSensor;
}

/// Each force sensor's body: its link, or (SceneParams::sensorPlates) a massless plate welded to the link
/// at the sensor frame (a weld adds no degree of freedom, so a massless body is allowed).
void Plant::addSensorFrames() {
  for (const ForceSensor& fs : model_.forceSensors) {
    const Frame& fr = model_.frames[fs.frame];
    SimTK::MobilizedBody& parent = tree_->matter.updMobilizedBody(tree_->linkBody.at(model_.bodyNames[fr.body]));
    sensorBody_.push_back(parent.getMobilizedBodyIndex());
    if (!scene_.sensorPlates) continue;
    SimTK::Body::Rigid plate(SimTK::MassProperties(0.0, SimTK::Vec3(0), SimTK::Inertia(0)));
    SimTK::MobilizedBody::Weld weld(parent, toSim(fr.placement), plate, SimTK::Transform());
    plates_.push_back(sensorBody_.back() = weld.getMobilizedBodyIndex());
  }
}

void Plant::addSite(const ContactSite& site, int group, Index dmcBody, int sensor) {
  if (scene_.contactModel == ContactModel::SimbodyMesh) {
    SimTK::ContactSurface surf(SimTK::ContactGeometry::Sphere(site.radius), material(site.material));
    if (site.kind != ContactSite::Free) surf.joinClique(robotClique_);
    if (site.kind == ContactSite::SensorPlane) surf.joinClique(environmentClique_);
    SimTK::Body& body = tree_->matter.updMobilizedBody(site.body).updBody();
    surfaceOrdinal_.push_back(body.addContactSurface(SimTK::Transform(toSim(site.station)), surf));
  }
  sites_.push_back(site);
  siteGroup_.push_back(group);
  siteSensor_.push_back(sensor);
  siteDmcBody_.push_back(dmcBody);
}

namespace {
/// The named contact a sphere's force counts towards: the one on its body, or, when the body carries
/// several (a heel and a toe, two patches of one thigh), the one whose frame origin is nearest the
/// sphere's centre (a tie: the first listed). contacts.size(): none ("other").
int sphereContact(const Model& m, const ContactSphere& sp) {
  int group = static_cast<int>(m.contacts.size());
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < m.contacts.size(); ++c) {
    const Frame& fr = m.frames[m.contacts[c].frame];
    const double d = (fr.placement.p - sp.center).norm();
    if (fr.body == sp.body && d < best) { best = d; group = static_cast<int>(c); }
  }
  return group;
}

/// The force sensor a sphere loads: that of a sensed contact on its body (the one it counts towards if
/// that is sensed, else the first listed), whichever contact the sphere counts towards -- the sensor
/// measures everything beyond it. -1: none.
int sphereSensor(const Model& m, const ContactSphere& sp, int group) {
  if (group < static_cast<int>(m.contacts.size()) && m.contacts[static_cast<std::size_t>(group)].sensed())
    return static_cast<int>(m.contacts[static_cast<std::size_t>(group)].sensor);
  for (const ContactSurface& c : m.contacts)
    if (c.sensed() && m.frames[c.frame].body == sp.body) return static_cast<int>(c.sensor);
  return -1;
}
}  // namespace

/// The model's contact spheres; those of a sensed contact load its sensor (and sit on its plate, if built).
void Plant::addRobotSpheres(const std::vector<bool>& planeOnSensor) {
  for (const ContactSphere& sp : model_.contactSpheres) {
    const int group = sphereContact(model_, sp), sensor = sphereSensor(model_, sp, group);
    ContactSite site = siteOf(ContactSite::Robot, tree_->linkBody.at(model_.bodyNames[sp.body]), sp.center, sp.radius,
                              scene_.robotMaterial);
    if (sensor >= 0) {
      const auto s = static_cast<std::size_t>(sensor);
      if (planeOnSensor[s]) continue;  // the hand is removed: its plane only
      if (scene_.sensorPlates) {
        site.body = plates_[s];
        site.station = model_.frames[model_.forceSensors[s].frame].placement.inverse().act(sp.center);
      }
    }
    addSite(site, group, sp.body, sensor);
  }
}

/// Each sensor plane as one large sphere on its sensor's body (link or plate), touching only the pendulums.
void Plant::addSensorPlanes(const SceneParams& scene) {
  for (const SensorPlane& sp : scene.sensorPlanes) {
    const auto s = static_cast<std::size_t>(model_.findForceSensor(sp.sensor));  // checked in sensorsWithPlanes
    // Centre on the inward normal, so the surface passes through the sensor origin.
    const Vec3 centre = -sp.radius * sp.outward.normalized();  // sensor frame
    const SE3& X = model_.frames[model_.forceSensors[s].frame].placement;
    const ContactSite site = siteOf(ContactSite::SensorPlane, sensorBody_[s], scene_.sensorPlates ? centre : X.act(centre),
                                    sp.radius, scene.robotMaterial);
    // Its truth is that of the sensor's contact, the first listed (or "other" when no contact names the sensor).
    int group = static_cast<int>(model_.contacts.size());
    for (std::size_t c = model_.contacts.size(); c-- > 0;)
      if (model_.contacts[c].sensor == static_cast<Index>(s)) group = static_cast<int>(c);
    addSite(site, group, kInvalidIndex, static_cast<int>(s));
  }
}

/// Each pendulum: a point mass on a pin about `axis` through the pivot, its contact sphere at the mass.
void Plant::addPendulums(const SceneParams& scene) {
  for (const PendulumParams& pp : scene.pendulums) {
    if (!(pp.mass > 0) || !(pp.radius > 0) || !(pp.length > pp.radius) || !(pp.axis.norm() > 0))
      throw ConfigError("pendulum '" + pp.name + "': mass, radius, length and axis must be positive");
    // The mobilizer's z is the swing axis; the mass hangs at -z_world.
    const Vec3 a = pp.axis.normalized();
    const Mat3 R = Quat::FromTwoVectors(Vec3::UnitZ(), a).toRotationMatrix();
    const Vec3 down = R.transpose() * Vec3(0, 0, -1);  // straight down in the pin frame
    SimTK::Body::Rigid bob(SimTK::MassProperties(pp.mass, toSim(Vec3(down * pp.length)),
                                                 SimTK::UnitInertia::sphere(pp.radius) * pp.mass +
                                                     SimTK::Inertia(toSim(Vec3(down * pp.length)), pp.mass)));
    SimTK::MobilizedBody::Pin pin(tree_->matter.updGround(), toSim(SE3(R, pp.pivot)), bob, SimTK::Transform());
    pendulum_.push_back(pin.getMobilizedBodyIndex());
    addSite(siteOf(ContactSite::Free, pin.getMobilizedBodyIndex(), Vec3(down * pp.length), pp.radius,
                   pp.material ? *pp.material : scene.environmentMaterial),
            -1);
  }
}

/// The ground (a half-space) and the table: the analytic element's environment, or on Simbody's ground
/// body a half-space and a brick mesh (mesh path). Called last: the element takes every site.
void Plant::addEnvironment(const SceneParams& scene) {
  if (scene.contactModel == ContactModel::Analytic) {
    ContactEnvironment env;
    env.ground = scene.ground;
    env.groundHeight = scene.groundHeight;
    env.table = scene.table.enabled;
    env.tableHalf = scene.table.size / 2.0;
    env.tableCenter = scene.table.topCenter - Vec3(0, 0, env.tableHalf.z());
    env.layerThickness = scene.table.layerThickness;
    env.material = lawMaterial(scene.environmentMaterial);
    env.transitionVelocity = scene.transitionVelocity;
    analytic_ = new AnalyticContact(tree_->matter, sites_, env);
    SimTK::Force::Custom(tree_->forces, analytic_);  // the force subsystem owns the element
    return;
  }
  const SimTK::ContactMaterial envMat = material(lawMaterial(scene.environmentMaterial));
  SimTK::Body& ground = tree_->matter.updGround().updBody();
  if (scene.ground) {
    // Simbody's half-space is x >= 0 with outward normal -x; rotate it so the solid is z <= groundHeight.
    SimTK::ContactSurface half(SimTK::ContactGeometry::HalfSpace(), envMat);
    half.joinClique(environmentClique_);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis),
                                              SimTK::Vec3(0, 0, scene.groundHeight)),
                             half);
  }
  if (scene.table.enabled) {
    // Simbody 3.7 has no sphere-brick tracker: the table is a triangle mesh of a brick.
    const Vec3 half = scene.table.size / 2.0;
    const SimTK::PolygonalMesh mesh = brickMesh(half, scene.table.meshEdgeLength, scene.table.meshTriangulation);
    const Vec3 centre = scene.table.topCenter - Vec3(0, 0, half.z());
    SimTK::ContactSurface top(SimTK::ContactGeometry::TriangleMesh(mesh), envMat, scene.table.layerThickness);
    top.joinClique(environmentClique_);
    ground.addContactSurface(SimTK::Transform(toSim(centre)), top);
  }
}

const SimTK::State& Plant::state() const { return state_; }
double Plant::time() const { return state_.getTime(); }

void Plant::setState(const VecX& q, const VecX& v, double t) {
  map_->toSimbody(q, v, state_);
  state_.setTime(t);
  for (std::size_t k = 0; k < pendulum_.size(); ++k) {
    const SimTK::MobilizedBody& pin = tree_->matter.getMobilizedBody(pendulum_[k]);
    pin.setOneQ(state_, 0, scene_.pendulums[k].releaseAngle);
    pin.setOneU(state_, 0, 0.0);
    if (t < scene_.pendulums[k].releaseTime) pin.lock(state_, SimTK::Motion::Position);
    else pin.unlock(state_);
  }
  torques_->setAllMobilityForces(state_, mobilityForces_);
  tree_->system.realize(state_, SimTK::Stage::Position);
  ++serial_;  // a factorization or a sensed evaluation of another configuration
  state_.autoUpdateDiscreteVariables();  // the contact tracker starts from this configuration
  truthTime_ = accelTime_ = -1.0;
}

void Plant::getState(VecX& q, VecX& v) const {
  q.resize(model_.nq);
  v.resize(model_.nv);
  tree_->system.realize(state_, SimTK::Stage::Velocity);  // a no-op unless the state changed
  map_->fromSimbody(state_, q, v);
}

void Plant::setJointTorques(const VecX& tau) {
  if (tau.size() != model_.numActuated()) throw std::invalid_argument("Plant::setJointTorques: wrong size");
  Eigen::Map<VecX> f = view(mobilityForces_);
  for (Index b = 1; b < model_.nbodies; ++b)
    if (model_.isActuated(b)) f[map_->uIndex(b)] = tau[model_.idxV[b] - model_.actuatedOffset()];
  torques_->setAllMobilityForces(state_, mobilityForces_);
  accelTime_ = -1.0;  // the accelerations (and the reactions) change with the torques
}

void Plant::lockJoints(bool locked) {
  for (Index b = 1; b < model_.nbodies; ++b) {
    if (!model_.isActuated(b)) continue;
    if (locked) map_->mobod(b).lock(state_, SimTK::Motion::Position);
    else map_->mobod(b).unlock(state_);
  }
  locked_ = locked;
  ++serial_;
  tree_->system.realize(state_, SimTK::Stage::Position);
  accelTime_ = truthTime_ = -1.0;
}

void Plant::updateMassMatrix(const SimTK::State& s, bool stepState) {
  StageScope a(profile_, StepProfile::Armature);
  map_->fromSimbody(s, qd_, vd_);
  crba(dynamicsModel(), data_, qd_);
  const auto rotor = view(armature());
  for (std::size_t j = 0; j < actuatedV_.size(); ++j) data_.M(actuatedV_[j], actuatedV_[j]) += rotor[actuatedU_[j]];
  massSerial_ = stepState ? serial_ : -1;  // a Runge-Kutta stage's matrix is no step state's
}

void Plant::factorArmature(const SimTK::State& s, bool stepState) {
  if (!stepState || massSerial_ != serial_) updateMassMatrix(s, stepState);
  StageScope a(profile_, StepProfile::Armature);
  // The tree's sparsity (no fill-in): a tenth of a dense Cholesky's cost on a humanoid.
  if (!treeFactor(dynamicsModel(), data_, data_.M))
    throw RuntimeError("Plant: the mass matrix with the rotor inertias is not positive definite");
  factoredSerial_ = stepState ? serial_ : -1;
}

void Plant::realizeDerivatives(SimTK::State& s) {
  setSimbodyGravity(s, true);
  {
    StageScope k(profile_, StepProfile::Kinematics);
    tree_->system.realize(s, SimTK::Stage::Velocity);
  }
  {
    StageScope f(profile_, StepProfile::Forces);
    tree_->system.realize(s, SimTK::Stage::Dynamics);
  }
  {
    StageScope a(profile_, StepProfile::ForwardDynamics);
    tree_->system.realize(s, SimTK::Stage::Acceleration);
  }
}

void Plant::derivatives(SimTK::State& s, SimTK::Vector& qdot, SimTK::Vector& udot, bool factor) {
  realizeDerivatives(s);
  assign(qdot, s.getQDot());
  assign(udot, s.getUDot());
  if (!rotorsMove()) return;
  if (scene_.armatureSolve == ArmatureSolve::PerStage) factorArmature(s, false);
  else if (factor && factoredSerial_ != serial_) factorArmature(s, true);
  addArmatureCorrection(s, udot);
}

void Plant::solveArmatureCorrection(const SimTK::Vector& udot) {
  StageScope a(profile_, StepProfile::Armature);
  // (M + D) udot = M udot_s  <=>  udot = udot_s + x,  (M + D) x = -D udot_s. D acts on joint rates only,
  // where Simbody's u and dmc's v coincide, so the solve runs in dmc coordinates.
  setArmatureRhs(udot);
  treeSolveInPlace(dynamicsModel(), data_, rhs_);
}

/// rhs_ = -D udot (dmc coordinates): the rotor inertias' share of the joint forces at Simbody's udot.
void Plant::setArmatureRhs(const SimTK::Vector& udot) {
  const Eigen::Map<const VecX> a = view(armature()), ud = view(udot);
  rhs_.setZero();
  for (std::size_t j = 0; j < actuatedV_.size(); ++j) rhs_[actuatedV_[j]] = -a[actuatedU_[j]] * ud[actuatedU_[j]];
}

void Plant::addArmatureCorrection(const SimTK::State& s, SimTK::Vector& udot) {
  solveArmatureCorrection(udot);
  addCorrection(s, udot);
}

void Plant::addCorrection(const SimTK::State& s, SimTK::Vector& udot) const {
  // The root block rotated by the root's orientation at s itself.
  const Mat3 R = model_.hasFreeFlyer() ? fromSim(map_->mobod(0).getBodyRotation(s)) : Mat3::Identity();
  toSimbodyU(R, rhs_, udot, true);
}

void Plant::toDmcV(const Mat3& R, const SimTK::Vector& us, VecX& v) const {
  const Eigen::Map<const VecX> u = view(us);
  for (Index b = 0; b < model_.nbodies; ++b) {
    const int iu = map_->uIndex(b), iv = model_.idxV[b];
    if (model_.jointType[b] == JointType::FreeFlyer) {
      const Vec3 w(u[iu], u[iu + 1], u[iu + 2]), lin(u[iu + 3], u[iu + 4], u[iu + 5]);
      v.segment<3>(iv) = R.transpose() * lin;
      v.segment<3>(iv + 3) = R.transpose() * w;
    } else if (model_.isActuated(b)) {
      v[iv] = u[iu];
    }
  }
}

void Plant::toSimbodyU(const Mat3& R, const VecX& v, SimTK::Vector& us, bool add) const {
  Eigen::Map<VecX> u = view(us);
  for (Index b = 0; b < model_.nbodies; ++b) {
    const int iu = map_->uIndex(b), iv = model_.idxV[b];
    if (model_.jointType[b] == JointType::FreeFlyer) {
      const Vec3 w = R * v.segment<3>(iv + 3), lin = R * v.segment<3>(iv);
      for (int i = 0; i < 3; ++i) {
        u[iu + i] = (add ? u[iu + i] : 0.0) + w[i];
        u[iu + 3 + i] = (add ? u[iu + 3 + i] : 0.0) + lin[i];
      }
    } else if (model_.isActuated(b)) {
      u[iu] = (add ? u[iu] : 0.0) + v[iv];
    }
  }
}

void Plant::normalizeRootQuaternion(SimTK::State& s) const {
  if (!model_.hasFreeFlyer()) return;
  // Simbody's Free mobilizer with quaternions: q = [quaternion (w, x, y, z), position].
  Eigen::Map<VecX> q = view(s.updQ());
  const int iq = map_->qIndex(0);
  q.segment<4>(iq) /= q.segment<4>(iq).norm();
}

void Plant::applyDisturbances(double t) {
  for (std::size_t k = 0; k < pendulum_.size(); ++k) {
    const SimTK::MobilizedBody& pin = tree_->matter.getMobilizedBody(pendulum_[k]);
    if (t >= scene_.pendulums[k].releaseTime && pin.isLocked(state_)) pin.unlock(state_);
  }
  if (disturbanceBody_.empty()) return;
  SimTK::Vector_<SimTK::SpatialVec>& f = bodyForces_;
  f.resize(tree_->matter.getNumBodies());  // no-op after the first step
  f.setToZero();
  tree_->system.realize(state_, SimTK::Stage::Position);
  disturbanceNow_.setZero();
  bodyForcesActive_ = false;
  for (std::size_t k = 0; k < disturbanceBody_.size(); ++k) {
    const Disturbance& d = scene_.disturbances[k];
    if (!(t >= d.start && t < d.start + d.duration)) continue;
    bodyForcesActive_ = true;
    tree_->matter.getMobilizedBody(disturbanceBody_[k]).applyForceToBodyPoint(state_, toSim(disturbanceStation_[k]),
                                                                              toSim(d.force), f);
    disturbanceNow_ += d.force;
  }
  torques_->setAllBodyForces(state_, f);
}

Vec3 Plant::pendulumPosition(std::size_t k) const {
  const SimTK::MobilizedBody& b = tree_->matter.getMobilizedBody(pendulum_.at(k));
  tree_->system.realize(state_, SimTK::Stage::Velocity);
  return fromSim(b.findStationLocationInGround(state_, b.getBodyMassCenterStation(state_)));
}

Vec3 Plant::pendulumVelocity(std::size_t k) const {
  const SimTK::MobilizedBody& b = tree_->matter.getMobilizedBody(pendulum_.at(k));
  tree_->system.realize(state_, SimTK::Stage::Velocity);
  return fromSim(b.findStationVelocityInGround(state_, b.getBodyMassCenterStation(state_)));
}

/// The frame's sensors evaluated this very state's dynamics, with the previous step's joint torques
/// and no disturbance force then or now (a lock change or a new state drops the realized stages).
bool Plant::canStartFromSensed() const {
  return scene_.reuseSensedDynamics && rotorsMove() && sensedSerial_ == serial_ && !sensedBodyForces_ &&
         !bodyForcesActive_ && state_.getSystemStage() >= SimTK::Stage::Velocity;
}

/// The step's first derivatives from the sensed evaluation: the dynamics are linear in the joint torques,
/// so (M + D) udot = M udot_s + dtau, i.e. udot = udot_s + (M + D)^-1 (dtau - D udot_s) -- the same result
/// as a fresh evaluation (to rounding: test Plant.AStepStartedFromTheSensedDynamicsEqualsAFreshOne)
/// without Simbody's second Dynamics and Acceleration realization of the instant.
void Plant::startFromSensed(SimTK::Vector& qdot, SimTK::Vector& udot) {
  const SimTK::State& s = state_;
  if (factoredSerial_ != serial_) factorArmature(s, true);
  StageScope a(profile_, StepProfile::Armature);
  assign(qdot, s.getQDot());
  assign(udot, sensedUdot_);
  setArmatureRhs(udot);
  addTorqueChangeSinceSensed(rhs_);
  treeSolveInPlace(dynamicsModel(), data_, rhs_);
  addCorrection(s, udot);
  ++startsFromSensed_;
}

void Plant::addTorqueChangeSinceSensed(VecX& rhs) const {
  const auto now = view(mobilityForces_), then = view(sensedMobility_);
  for (Index b = 1; b < model_.nbodies; ++b)
    if (model_.isActuated(b)) rhs[model_.idxV[b]] += now[map_->uIndex(b)] - then[map_->uIndex(b)];
}

void Plant::advance() {
  StageScope scope(profile_, StepProfile::Integrator);
  SimTK::State& s = state_;
  const double t0 = s.getTime(), h = h_;
  applyDisturbances(t0 + 0.5 * h);
  assign(q0_, s.getQ());
  assign(u0_, s.getU());
  if (fusedImplicitEuler()) {
    startLinearlyImplicit(h);
  } else if (canStartFromSensed() && !sensedFromForces_) {
    startFromSensed(k1q_, k1u_);
  } else {
    derivatives(s, k1q_, k1u_, true);
  }
  switch (scene_.integrator) {
    case Integrator::SemiImplicitEuler: advanceSemiImplicit(h); break;
    case Integrator::LinearlyImplicitEuler:
      if (fusedImplicitEuler()) advanceSemiImplicit(h);  // k1 is already W^-1 f
      else advanceLinearlyImplicit(h);
      break;
    case Integrator::Rosenbrock2: advanceRosenbrock2(h); break;
    case Integrator::Kutta3: advanceKutta3(h); break;
  }
  for (int i = 0; i < s.getNQ(); ++i)
    if (!std::isfinite(s.getQ()[i])) throw RuntimeError("Plant::advance: the state is not finite");
  for (int i = 0; i < s.getNU(); ++i)
    if (!std::isfinite(s.getU()[i])) throw RuntimeError("Plant::advance: the state is not finite");
  ++serial_;
  if (tracker_) {  // accept the step: the contact tracker's "previous contacts" (mesh path)
    tree_->system.realize(s, SimTK::Stage::Position);
    s.autoUpdateDiscreteVariables();
  }
}

/// u1 = u0 + h udot(q0, u0), then q1 = q0 + h N(q0) u1 (k1 is the start's derivatives).
void Plant::advanceSemiImplicit(double h) {
  SimTK::State& s = state_;
  view(s.updU()) = view(u0_) + h * view(k1u_);  // invalidates Velocity only: q0's Position stage stays realized
  tree_->matter.multiplyByN(s, false, s.getU(), k2q_);
  view(s.updQ()) = view(q0_) + h * view(k2q_);
  normalizeRootQuaternion(s);
  s.setTime(s.getTime() + h);
}

/// Kutta's third-order method: k1 at t, k2 at t + h/2, k3 at t + h from y - h k1 + 2 h k2.
void Plant::advanceKutta3(double h) {
  SimTK::State& s = state_;
  const double t0 = s.getTime();
  const auto q0 = view(q0_), u0 = view(u0_), k1q = view(k1q_), k1u = view(k1u_);
  auto set = [&](double t, const auto& q, const auto& u) {
    s.setTime(t);
    view(s.updQ()) = q;
    view(s.updU()) = u;
    normalizeRootQuaternion(s);
  };
  set(t0 + 0.5 * h, q0 + 0.5 * h * k1q, u0 + 0.5 * h * k1u);
  derivatives(s, k2q_, k2u_, false);
  const auto k2q = view(k2q_), k2u = view(k2u_);
  set(t0 + h, q0 + h * (2 * k2q - k1q), u0 + h * (2 * k2u - k1u));
  derivatives(s, k3q_, k3u_, false);
  set(t0 + h, q0 + h / 6 * (k1q + 4 * k2q + view(k3q_)), u0 + h / 6 * (k1u + 4 * k2u + view(k3u_)));
}

const SimTK::Vector& Plant::udot() {
  derivatives(state_, k1q_, udot_, true);
  return udot_;
}

void Plant::updateContacts() {
  if (truthTime_ == state_.getTime()) return;
  StageScope scope(profile_, StepProfile::Truth);
  for (auto& t : truth_) t = ContactTruth{};
  if (plates_.empty()) std::fill(sensorWrench_.begin(), sensorWrench_.end(), Vec6::Zero());
  if (analytic_) updateContactsAnalytic();
  else updateContactsSimbody();
  finishTruth();
  truthTime_ = state_.getTime();
}

void Plant::addSiteForce(int k, const Vec3& point, const Vec3& force, const Vec3& pureMoment) {
  const Vec3 moment = pureMoment + point.cross(force);  // about the world origin
  const int group = siteGroup_[static_cast<std::size_t>(k)], sensor = siteSensor_[static_cast<std::size_t>(k)];
  if (group >= 0) {
    ContactTruth& t = truth_[static_cast<std::size_t>(group)];
    t.force += force;
    t.moment += moment;
    ++t.activePoints;
  }
  if (sensor >= 0 && plates_.empty()) {
    sensorWrench_[static_cast<std::size_t>(sensor)].head<3>() += force;
    sensorWrench_[static_cast<std::size_t>(sensor)].tail<3>() += moment;
  }
}

/// The sums about the world origin moved to their frames: each named contact's moment about its frame's
/// origin (world axes); each sensor's wrench about its origin, in its axes.
void Plant::finishTruth() {
  for (std::size_t g = 0; g < model_.contacts.size(); ++g) {
    const Frame& fr = model_.frames[model_.contacts[g].frame];
    const SimTK::Transform& X = tree_->matter.getMobilizedBody(groupBody_[g]).getBodyTransform(state_);
    ContactTruth& t = truth_[g];
    t.moment -= fromSim(X * toSim(fr.placement.p)).cross(t.force);
  }
  if (!plates_.empty()) return;
  for (std::size_t k = 0; k < sensorBody_.size(); ++k) {
    const SE3& placement = model_.frames[model_.forceSensors[k].frame].placement;
    const SimTK::Transform X = tree_->matter.getMobilizedBody(sensorBody_[k]).getBodyTransform(state_) * toSim(placement);
    const Mat3 Rt = fromSim(X.R()).transpose();
    const Vec3 f = sensorWrench_[k].head<3>(), n = sensorWrench_[k].tail<3>() - fromSim(X.p()).cross(f);
    sensorWrench_[k] << Rt * f, Rt * n;
  }
}

void Plant::updateContactsAnalytic() {
  tree_->system.realize(state_, SimTK::Stage::Velocity);
  for (const SiteContact& c : analytic_->pairsAt(state_, pairs_)) {
    addSiteForce(c.site, c.point, c.force, Vec3::Zero());
    if (c.other >= 0) addSiteForce(c.other, c.point, Vec3(-c.force), Vec3::Zero());
  }
}

void Plant::updateContactsSimbody() {
  const SimTK::State& s = state_;
  tree_->system.realize(s, SimTK::Stage::Dynamics);
  const SimTK::ContactSnapshot& snap = tracker_->getActiveContacts(s);
  const int n = contact_->getNumContactForces(s);
  for (int i = 0; i < n; ++i) {
    const SimTK::ContactForce& f = contact_->getContactForce(s, i);
    const SimTK::Contact& c = snap.getContactById(f.getContactId());
    // Both sides that are sites (the ground's and the table's surfaces are not).
    const SimTK::SpatialVec& w = f.getForceOnSurface2();  // [pure moment, force] at the contact point
    for (std::size_t k = 0; k < surfaceIndex_.size(); ++k) {
      const double sign = surfaceIndex_[k] == c.getSurface2() ? 1.0 : surfaceIndex_[k] == c.getSurface1() ? -1.0 : 0.0;
      if (sign != 0.0) addSiteForce(static_cast<int>(k), fromSim(f.getContactPoint()), sign * fromSim(w[1]), sign * fromSim(w[0]));
    }
  }
}

const std::vector<ContactTruth>& Plant::contacts() {
  updateContacts();
  return truth_;
}

/// The frame's sensed accelerations from the inverse dynamics (forcesLessBias) rather than Simbody's forward
/// dynamics: the contact-implicit Euler's steps between frames solve the same system (plant_implicit.cpp),
/// and the step that starts at the frame needs A = M + D factored at this state anyway.
bool Plant::sensesFromForces() const {
  return fusedImplicitEuler() && pendulum_.empty() && plates_.empty() && scene_.inverseDynamicsStart;
}

void Plant::realizeAccelerations() {
  const SimTK::State& s = state_;
  if (accelTime_ == s.getTime()) return;
  if (sensesFromForces()) {
    senseFromForces();
    accelTime_ = s.getTime();
    return;
  }
  sensedFromForces_ = false;
  setSimbodyGravity(state_, true);
  StageScope scope(profile_, StepProfile::Truth);
  tree_->system.realize(s, SimTK::Stage::Acceleration);
  assign(sensedUdot_, s.getUDot());  // for the step that starts here (startFromSensed)
  assign(sensedMobility_, mobilityForces_);
  sensedSerial_ = serial_;
  sensedBodyForces_ = bodyForcesActive_;
  for (std::size_t k = 0; k < plates_.size(); ++k) {
    const SimTK::MobilizedBody& plate = tree_->matter.getMobilizedBody(plates_[k]);
    // Reaction of the link on the (massless) plate, at the plate origin, ground axes: [moment, force].
    const SimTK::SpatialVec r = plate.findMobilizerReactionOnBodyAtMInGround(s);
    const Mat3 R = fromSim(plate.getBodyRotation(s));
    sensorWrench_[k] << -(R.transpose() * fromSim(r[1])), -(R.transpose() * fromSim(r[0]));
  }
  // The IMUs feel the accelerations the plant integrates: Simbody's corrected for the rotor inertias it
  // does not model (derivatives()). Simbody's own realized accelerations leave the rotors out, and are
  // several times larger wherever the joints accelerate (a 0.7 m/s^2 lift read as 3.8 m/s^2). The
  // correction x (dmc coordinates) moves a point's acceleration by its Jacobian times x: the velocity
  // terms are the same.
  const bool rotors = rotorsMove();
  if (rotors) {
    if (scene_.armatureSolve == ArmatureSolve::PerStage) factorArmature(s, false);
    else if (factoredSerial_ != serial_) factorArmature(s, true);  // this configuration's, not the last step's
    solveArmatureCorrection(s.getUDot());  // data_.J and its placements are s's: the factor's crba made them
  }
  for (std::size_t k = 0; k < model_.imus.size(); ++k) {
    const SimTK::MobilizedBody& mb = imuBody(k);
    Vec3 a = fromSim(mb.findStationAccelerationInGround(s, imuStation(k)));
    if (rotors) {
      getFrameJacobian(dynamicsModel(), data_, model_.imus[k].frame, ReferenceFrame::WorldAligned, imuJacobian_);
      a += imuJacobian_.topRows<3>() * rhs_;
    }
    setImu(k, a);
  }
  accelTime_ = s.getTime();
}

/// A T^T udot = T^T (f - c) (forcesLessBias, as the steps between frames take it) solved with A's tree
/// factor: udot, the rotors' share included, in one solve -- Simbody's forward dynamics plus the armature
/// correction, to rounding (test Plant.TheSensorsReadTheSameFromTheInverseDynamics). T^T (f - c) is kept
/// for the step that starts here.
void Plant::senseFromForces() {
  SimTK::State& s = state_;
  {
    StageScope k(profile_, StepProfile::Kinematics);
    tree_->system.realize(s, SimTK::Stage::Velocity);
  }
  rootRotation_ = fromSim(map_->mobod(0).getBodyRotation(s));
  setImplicitRhsFromForces(s);
  StageScope scope(profile_, StepProfile::Truth);
  sensedRhs_ = rhs_;
  assign(sensedMobility_, mobilityForces_);
  sensedSerial_ = serial_;
  sensedBodyForces_ = bodyForcesActive_;
  sensedFromForces_ = true;
  ++framesSensedFromForces_;
  if (factoredSerial_ != serial_) factorArmature(s, true);
  treeSolveInPlace(dynamicsModel(), data_, rhs_);
  // The IMUs' accelerations from dmc's forward pass at s with dmc's vdot = T^T udot - T^T Tdot v (Simbody's
  // body accelerations from its udot allocate on every call).
  imuVdot_ = rhs_ + udotZeroInDmc_;
  forwardKinematics(dynamicsModel(), bias_, qd_, vd_, imuVdot_);
  for (std::size_t k = 0; k < model_.imus.size(); ++k)
    setImu(k, frameClassicalAcceleration(dynamicsModel(), bias_, model_.imus[k].frame, ReferenceFrame::WorldAligned).lin);
}

const SimTK::MobilizedBody& Plant::imuBody(std::size_t k) const {
  const Frame& fr = model_.frames[model_.imus[k].frame];
  return tree_->matter.getMobilizedBody(tree_->linkBody.at(model_.bodyNames[fr.body]));
}

SimTK::Vec3 Plant::imuStation(std::size_t k) const {
  return toSim(Vec3(model_.frames[model_.imus[k].frame].placement.p));
}

/// IMU k's truth at state_ (realized to Velocity) with its station's acceleration `a` (world).
void Plant::setImu(std::size_t k, const Vec3& a) {
  const Frame& fr = model_.frames[model_.imus[k].frame];
  const SimTK::MobilizedBody& mb = imuBody(k);
  const SimTK::Vec3 station = imuStation(k);
  ImuTruth& t = imu_[k];
  t.rotation = fromSim(mb.getBodyRotation(state_)) * fr.placement.R;
  t.position = fromSim(mb.findStationLocationInGround(state_, station));
  t.velocity = fromSim(mb.findStationVelocityInGround(state_, station));
  t.specificForce = t.rotation.transpose() * (a - model_.gravity);
  t.angularVelocity = t.rotation.transpose() * fromSim(mb.getBodyAngularVelocity(state_));
}

const std::vector<Vec6>& Plant::forceSensorWrenches() {
  if (plates_.empty()) updateContacts();
  else realizeAccelerations();  // the plates' reactions
  return sensorWrench_;
}

const std::vector<ImuTruth>& Plant::imus() {
  realizeAccelerations();
  return imu_;
}

Vec3 Plant::totalContactForce() {
  updateContacts();
  Vec3 f = Vec3::Zero();
  for (const auto& t : truth_) f += t.force;
  return f;
}

double Plant::energy() const {
  const SimTK::State& s = state_;
  tree_->system.realize(s, SimTK::Stage::Dynamics);
  double rotors = 0.0;
  for (int iu : actuatedU_) rotors += 0.5 * armatureU_[iu] * s.getU()[iu] * s.getU()[iu];
  const double gravity = simbodyGravityOn_ ? 0.0 : gravityPotentialEnergy(s);  // else in Simbody's sum
  return tree_->system.calcKineticEnergy(s) + tree_->system.calcPotentialEnergy(s) + gravity + rotors;
}

/// Simbody's gravity element adds every body's weight in the Dynamics stage. The inverse-dynamics paths
/// (forcesLessBias: the default step and the frames' sensors) leave gravity to dmc's RNEA and would only
/// subtract those weights again (3 % of the default step's instructions), so the element is at zero
/// magnitude there, and at its own wherever Simbody turns forces into accelerations (its forward dynamics).
/// The magnitude is a Dynamics-stage parameter: switching it keeps the realized kinematics.
void Plant::setSimbodyGravity(const SimTK::State& s, bool on) {
  // The flag mirrors state_ alone: an evaluation on another state would get the other gravity silently.
  if (&s != &state_) throw std::logic_error("Plant: Simbody's gravity switch acts on the plant's own state only");
  if (on == simbodyGravityOn_) return;
  tree_->gravity->setMagnitude(state_, on ? tree_->gravity->getDefaultMagnitude() : 0.0);
  simbodyGravityOn_ = on;
}

/// Simbody's own sum (Force::Gravity, zero height 0): -m g . p_com over the bodies, in its order.
double Plant::gravityPotentialEnergy(const SimTK::State& s) const {
  const SimTK::Vec3 g = tree_->gravity->getDefaultGravityVector();
  double pe = 0.0;
  for (SimTK::MobilizedBodyIndex b(1); b < tree_->matter.getNumBodies(); ++b) {
    const SimTK::MobilizedBody& mb = tree_->matter.getMobilizedBody(b);
    const SimTK::MassProperties& mp = mb.getBodyMassProperties(s);
    const SimTK::Transform& X = mb.getBodyTransform(s);
    pe -= mp.getMass() * (~g * (X.p() + X.R() * mp.getMassCenter()));
  }
  return pe;
}

}  // namespace dmc::sim
