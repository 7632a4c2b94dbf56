// The plant's integrators implicit in the contact velocities (plant.hpp: Integrator::LinearlyImplicitEuler
// and Integrator::Rosenbrock2).
//
// Why: the compliant contact's Stribeck friction is a steep viscous law below its transition velocity
// (mu_s f_n / v_t: about 3e4 N s/m under a loaded palm at 0.01 m/s) and an arm whose harmonic drives are
// springs leaves only the forearm's mass behind it, so h * damping / mass reaches about 5 at the 0.5 ms
// step -- outside every explicit method's stability region (Kutta's third order method's ends at 2.5). The
// result is a numerical chatter of the palms' friction between +-mu f_n that walks the robot across the
// table (found in experiment A with joint elasticity; at a quarter of the step it is gone).
//
// How: a W-method (Rosenbrock type) with the Jacobian of the accelerations in the contact velocities,
//   W = I + gamma h A^-1 K,   K = sum over touching pairs of J_k^T D_k J_k,   A = M + D_rotors,
// D_k the pair's damping (SiteContact::damping, 3 x 3) and J_k its point's Jacobian. W is formed at the
// step's start state and kept for its stages (a W-method keeps its order for any approximation of the
// Jacobian, so the neglected terms -- contact stiffness, the Stribeck fall, friction's change with the
// normal force -- cost stability margin, not accuracy). In dmc's coordinates W^-1 x = (A + gamma h K)^-1 A x.
// K of a body couples only the coordinates that move it -- the root's and its chain's, each an ancestor
// of the other -- so A + gamma h K keeps the tree's sparsity and factors along the tree without fill-in
// (tree_cholesky.hpp), like A itself: a few microseconds a step, no heap.
// Only the robot's pairs against the ground and the table enter K; a robot sphere against a free body
// (the impact's pendulum) stays explicit: the pendulum's own coordinates are not the controller model's.
#include "plant.hpp"

#include <dmc/errors.hpp>
#include <dmc/rnea.hpp>
#include <dmc/tree_cholesky.hpp>

#include <algorithm>
#include <stdexcept>

namespace dmc::sim {

int Plant::evaluationsPerStep() const {
  switch (scene_.integrator) {
    case Integrator::Kutta3: return 3;
    case Integrator::Rosenbrock2: return 2;
    case Integrator::SemiImplicitEuler:
    case Integrator::LinearlyImplicitEuler: return 1;
  }
  return 3;
}

/// Which dmc bodies carry a touching robot sphere now (against the ground or the table), and their damping
/// on the body's twist at the world origin [v_O; w] (data.J's columns): v_point = v_O - [p]x w.
void Plant::collectContactDamping(const SimTK::State& s) {
  const std::vector<SiteContact>& pairs = analytic_->pairsAt(s, dampingPairs_);  // the Dynamics stage's, mostly
  for (const Index b : dampedBodies_) bodyDamping_[static_cast<std::size_t>(b)].setZero();
  dampedBodies_.clear();
  for (const SiteContact& c : pairs) {
    const Index b = siteDmcBody_[static_cast<std::size_t>(c.site)];
    if (c.other >= 0 || b == kInvalidIndex) continue;
    Mat6& D = bodyDamping_[static_cast<std::size_t>(b)];
    if (std::find(dampedBodies_.begin(), dampedBodies_.end(), b) == dampedBodies_.end()) dampedBodies_.push_back(b);
    Eigen::Matrix<double, 3, 6> phi;
    phi.leftCols<3>() = Mat3::Identity();
    phi.rightCols<3>() = -skew(c.point);
    D.noalias() += phi.transpose() * c.damping * phi;
  }
}

/// implicitMatrix_ = A + gammaH K, K = sum over damped bodies of J^T D J on the coordinates that move the
/// body (data_.J: the step state's joint columns, from factorArmature's crba). Its lower triangle only:
/// all that the tree factor and the root block's LLT read (the upper one keeps A's entries).
void Plant::assembleImplicitMatrix(double gammaH) {
  implicitMatrix_ = data_.M;
  for (const Index b : dampedBodies_) {
    supportColumns_.clear();
    for (Index a = b; a >= 0; a = model_.parent[a])
      for (int k = 0; k < model_.jointNv[a]; ++k) supportColumns_.push_back(model_.idxV[a] + k);
    std::sort(supportColumns_.begin(), supportColumns_.end());
    const Mat6& D = bodyDamping_[static_cast<std::size_t>(b)];
    const std::size_t n = supportColumns_.size();
    for (std::size_t c = 0; c < n; ++c) {
      const int i = supportColumns_[c];
      const Vec6 f = D * data_.J.col(i);
      for (std::size_t r = c; r < n; ++r) {  // rows j >= i
        const int j = supportColumns_[r];
        implicitMatrix_(j, i) += gammaH * data_.J.col(j).dot(f);
      }
    }
  }
}

void Plant::factorContactImplicit(const SimTK::State& s, double gammaH) {
  implicitActive_ = false;
  if (!analytic_ || !model_.hasFreeFlyer()) return;
  StageScope a(profile_, StepProfile::Armature);
  if (massSerial_ != serial_) updateMassMatrix(s, true);  // data_.M = M + D and data_.J at the step's start
  collectContactDamping(s);
  if (dampedBodies_.empty()) return;
  assembleImplicitMatrix(gammaH);
  // Locked joints leave one rigid body: its root block alone (the joints do not accelerate).
  const bool pd = locked_ ? (rootFactor_.compute(implicitMatrix_.topLeftCorner<6, 6>()), rootFactor_.info() == Eigen::Success)
                          : treeFactor(dynamicsModel(), data_.ancestorsV, implicitMatrix_, implicitFactor_);
  if (!pd) throw RuntimeError("Plant: M + D + gamma h K (the contact-implicit step's matrix) is not positive definite");
  rootRotation_ = fromSim(map_->mobod(0).getBodyRotation(s));
  implicitActive_ = true;
}

/// x <- W^-1 x = (A + gamma h K)^-1 A x on the robot's coordinates (Simbody u order in and out). W is one
/// matrix in Simbody's u for the whole step: the root block's rotation in T is the step start's in every
/// stage (toDmcV / toSimbodyU).
void Plant::solveContactImplicit(SimTK::Vector& x) {
  if (!implicitActive_) return;
  StageScope a(profile_, StepProfile::Armature);
  toDmcV(rootRotation_, x, implicitV_);
  if (locked_) {  // the joints do not accelerate: only the root block changes
    rhs_ = implicitV_;
    rhs_.head<6>().noalias() = data_.M.topLeftCorner<6, 6>() * implicitV_.head<6>();
    rootFactor_.solveInPlace(rhs_.head<6>());
  } else {
    rhs_.noalias() = data_.M * implicitV_;
    treeSolveInPlace(dynamicsModel(), data_.ancestorsV, implicitFactor_, rhs_);
  }
  toSimbodyU(rootRotation_, rhs_, x, false);
}

bool Plant::fusedImplicitEuler() const {
  return scene_.integrator == Integrator::LinearlyImplicitEuler && rotorsMove() && !locked_ && analytic_ &&
         model_.hasFreeFlyer();
}

/// rhs_ = T^T (f - c) at s: the applied forces (joint torques, contact and pushes from Simbody's Dynamics
/// stage, gravity from the RNEA) less the velocity terms, in dmc coordinates (forcesLessBias). With no
/// pendulum, Simbody's tree is the robot's, and T^T (f - c) = T^T M udot_s = (M + D) T^T udot: the right
/// side of the step's solve without Simbody's articulated-body forward dynamics.
void Plant::setImplicitRhsFromForces(SimTK::State& s) {
  setSimbodyGravity(s, false);  // the RNEA's
  {
    StageScope f(profile_, StepProfile::Forces);
    tree_->system.realize(s, SimTK::Stage::Dynamics);
  }
  StageScope a(profile_, StepProfile::ForwardDynamics);
  forcesLessBias(s, rhs_);
}

/// out = T^T (f - c) at s (realized to Dynamics with Simbody's gravity off; rootRotation_ its root's) from
/// dmc's RNEA on the plant's own inertias, with gravity, and every Simbody body's applied forces moved onto
/// the dmc body it is part of. It is Simbody's inverse dynamics at zero acceleration
/// (calcResidualForceIgnoringConstraints gives c - f to rounding: test
/// Plant.ItsForcesLessBiasAreSimbodysInverseDynamics), which allocates on every call. Simbody's udot = 0
/// is dmc's vdot = -T^T Tdot v: the root's linear acceleration -w x v in the root frame (Simbody's root u
/// is in ground axes, dmc's in the root's), zero elsewhere.
void Plant::forcesLessBias(const SimTK::State& s, VecX& out) {
  if (!pendulum_.empty()) throw std::logic_error("Plant::forcesLessBias: a pendulum is not the robot's");
  if (simbodyGravityOn_) throw std::logic_error("Plant::forcesLessBias: Simbody's gravity must be off (the RNEA's)");
  // Each body's [moment about its origin; force] in ground axes, 6 doubles a body (element access is an
  // out-of-line call in Simbody).
  const SimTK::Vector_<SimTK::SpatialVec>& F = tree_->system.getRigidBodyForces(s, SimTK::Stage::Dynamics);
  if (!F.hasContiguousData()) throw std::logic_error("Plant: Simbody's body forces are not contiguous");
  const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> f(F.getContiguousScalarData(), 6, F.size());
  std::fill(bodyWrench_.begin(), bodyWrench_.end(), Force::Zero());
  for (int k = 1; k < F.size(); ++k) {
    const Index b = bodyOwner_[static_cast<std::size_t>(k)];
    const Vec6 w = f.col(k);
    Force& sum = bodyWrench_[static_cast<std::size_t>(b)];  // about b's origin, world axes
    sum.lin += w.tail<3>();
    sum.ang += w.head<3>();
    if (!ownBody_[static_cast<std::size_t>(k)]) {  // a plate or a welded link: its origin is not b's
      const SimTK::MobilizedBodyIndex kb(k);
      const Vec3 r = fromSim(tree_->matter.getMobilizedBody(kb).getBodyOriginLocation(s) - map_->mobod(b).getBodyOriginLocation(s));
      sum.ang += r.cross(Vec3(w.tail<3>()));
    }
  }
  map_->fromSimbody(s, qd_, vd_);
  udotZeroInDmc_.setZero();
  if (model_.hasFreeFlyer()) udotZeroInDmc_.head<3>() = -vd_.segment<3>(3).cross(vd_.head<3>());
  rneaBodyWrenches(dynamicsModel(), bias_, qd_, vd_, udotZeroInDmc_, bodyWrench_.data(), ReferenceFrame::WorldAligned);
  out.setZero();
  toDmcV(rootRotation_, tree_->system.getMobilityForces(s, SimTK::Stage::Dynamics), out);
  out -= bias_.tau;
}

VecX Plant::forcesLessBias() {
  setSimbodyGravity(state_, false);
  tree_->system.realize(state_, SimTK::Stage::Dynamics);
  rootRotation_ = fromSim(map_->mobod(0).getBodyRotation(state_));
  VecX out(model_.nv);
  forcesLessBias(state_, out);
  return out;
}

void Plant::setImplicitRhs(const SimTK::Vector& udotS, bool sensed) {
  toDmcV(rootRotation_, udotS, implicitV_);
  rhs_.noalias() = data_.M * implicitV_;  // (M + D) T^T udot_s ...
  const auto rotor = view(armature());
  for (std::size_t j = 0; j < actuatedV_.size(); ++j)  // ... - D T^T udot_s
    rhs_[actuatedV_[j]] -= rotor[actuatedU_[j]] * implicitV_[actuatedV_[j]];
  if (sensed) addTorqueChangeSinceSensed(rhs_);
}

/// k1 = W^-1 f(q0, u0) = T (A + h K)^-1 (A T^T udot) with A T^T udot from Simbody's udot_s (setImplicitRhs):
/// the same k1 as derivatives() then solveContactImplicit(), to rounding, without factoring A itself
/// (nothing touching: K = 0 and the solve is A's). The start takes the frame's sensed evaluation where it
/// can, as startFromSensed does; elsewhere, on a robot alone, A T^T udot = T^T (f - c) straight from the
/// inverse dynamics (setImplicitRhsFromForces: no forward dynamics at all).
void Plant::startLinearlyImplicit(double h) {
  SimTK::State& s = state_;
  const bool sensed = canStartFromSensed(), fromForces = !sensed && pendulum_.empty() && scene_.inverseDynamicsStart;
  const bool sensedForces = sensed && sensedFromForces_;  // the frame's T^T (f - c), corrected for the torques
  if (!sensed) {
    StageScope k(profile_, StepProfile::Kinematics);
    tree_->system.realize(s, SimTK::Stage::Velocity);
  }
  rootRotation_ = fromSim(map_->mobod(0).getBodyRotation(s));
  if (fromForces || sensedForces) {
    if (sensedForces) {
      rhs_ = sensedRhs_;
      addTorqueChangeSinceSensed(rhs_);
    } else {
      setImplicitRhsFromForces(s);
      ++startsFromForces_;
    }
    k1u_.resize(s.getNU());  // every entry is the robot's: all written below
  } else {
    if (!sensed) realizeDerivatives(s);
    assign(k1u_, sensed ? sensedUdot_ : s.getUDot());  // the pendulums' entries stay explicit
  }
  assign(k1q_, s.getQDot());
  if (massSerial_ != serial_) updateMassMatrix(s, true);
  StageScope a(profile_, StepProfile::Armature);
  if (!fromForces && !sensedForces) setImplicitRhs(k1u_, sensed);
  collectContactDamping(s);
  implicitActive_ = false;  // k1 needs no later solve
  if (dampedBodies_.empty()) {
    if (factoredSerial_ != serial_) factorArmature(s, true);
    treeSolveInPlace(dynamicsModel(), data_, rhs_);
  } else {
    assembleImplicitMatrix(h);
    if (!treeFactor(dynamicsModel(), data_.ancestorsV, implicitMatrix_, implicitFactor_))
      throw RuntimeError("Plant: M + D + gamma h K (the contact-implicit step's matrix) is not positive definite");
    treeSolveInPlace(dynamicsModel(), data_.ancestorsV, implicitFactor_, rhs_);
  }
  toSimbodyU(rootRotation_, rhs_, k1u_, false);
  if (sensed) ++startsFromSensed_;
}

/// u1 = u0 + h W^-1 udot(q0, u0) (gamma = 1), then q1 = q0 + h N(q0) u1: semi-implicit Euler with the
/// contact damping implicit (k1 is the start's derivatives).
void Plant::advanceLinearlyImplicit(double h) {
  SimTK::State& s = state_;
  factorContactImplicit(s, h);
  solveContactImplicit(k1u_);
  advanceSemiImplicit(h);
}

/// Verwer et al.'s ROS2 (1999; second order, L-stable, gamma = 1 + 1/sqrt 2):
///   W k1 = f(y0),  W k2 = f(y0 + h k1) - 2 k1,  y1 = y0 + h (3/2 k1 + 1/2 k2),
/// W acting on u only (q's rows of the Jacobian are left out), so q advances by Heun's rule.
void Plant::advanceRosenbrock2(double h) {
  SimTK::State& s = state_;
  const double t0 = s.getTime(), gamma = 1.0 + 1.0 / std::sqrt(2.0);
  factorContactImplicit(s, gamma * h);
  solveContactImplicit(k1u_);
  const auto q0 = view(q0_), u0 = view(u0_), k1q = view(k1q_), k1u = view(k1u_);
  s.setTime(t0 + h);
  view(s.updQ()) = q0 + h * k1q;
  view(s.updU()) = u0 + h * k1u;
  normalizeRootQuaternion(s);
  derivatives(s, k2q_, k2u_, false);
  view(k2q_) -= 2.0 * k1q;
  view(k2u_) -= 2.0 * k1u;
  solveContactImplicit(k2u_);  // the same W as k1's
  view(s.updQ()) = q0 + h * (1.5 * k1q + 0.5 * view(k2q_));
  view(s.updU()) = u0 + h * (1.5 * k1u + 0.5 * view(k2u_));
  normalizeRootQuaternion(s);
}

}  // namespace dmc::sim
