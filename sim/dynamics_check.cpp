#include "dynamics_check.hpp"

#include "state_map.hpp"
#include "urdf_simbody.hpp"

#include <dmc/errors.hpp>
#include <dmc/dmc.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace dmc::sim {
namespace {


/// Raises `worst` to `e` keeping a NaN once seen (std::max(worst, NaN) returns worst: a NaN result would
/// leave the error at 0 and pass).
void keepWorst(double& worst, double e) {
  if (!std::isnan(worst) && !(e <= worst)) worst = e;
}

/// |a - ref|_F / |ref|_F; NaN when either side is not finite (a finite-looking ratio of infinities must not
/// pass).
double relErr(const MatX& a, const MatX& ref) {
  if (!a.allFinite() || !ref.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const double n = ref.norm();
  return (a - ref).norm() / (n > 1e-300 ? n : 1.0);
}

/// External wrenches on every contact and sensor frame (or on the last body's frame if there are none).
std::vector<FrameWrench> wrenchFrames(const Model& model) {
  std::vector<FrameWrench> fext;
  for (Index f = 0; f < static_cast<Index>(model.frames.size()); ++f)
    if (model.frames[f].type == FrameType::Contact || model.frames[f].type == FrameType::Sensor)
      fext.push_back({f, Force::Zero(), ReferenceFrame::Local});
  if (fext.empty()) fext.push_back({static_cast<Index>(model.frames.size() - 1), Force::Zero(), ReferenceFrame::Local});
  return fext;
}

MatX simbodyMassMatrix(const SimbodyTree& tree, const SimTK::State& s, int nu) {
  SimTK::Matrix Ms;
  tree.matter.calcM(s, Ms);
  MatX M(nu, nu);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nu; ++j) M(i, j) = Ms(i, j);
  return M;
}

/// Simbody's gravity with `fext` added as body forces (at the body origin, in ground axes); d holds the
/// kinematics of the sample.
SimTK::Vector_<SimTK::SpatialVec> bodyForces(const Model& model, const Data& d, const SimbodyTree& tree,
                                             const SimTK::State& s, const std::vector<FrameWrench>& fext) {
  SimTK::Vector_<SimTK::SpatialVec> forces = tree.gravity->getBodyForces(s);
  for (const auto& w : fext) {
    const Frame& fr = model.frames[w.frame];
    const SE3 oMf = d.oMi[fr.body] * fr.placement;
    Vec3 fw = Vec3::Zero(), nw = Vec3::Zero();  // world axes, moment about the frame origin
    switch (w.reference) {
      case ReferenceFrame::Local: fw = oMf.R * w.wrench.lin; nw = oMf.R * w.wrench.ang; break;
      case ReferenceFrame::WorldAligned: fw = w.wrench.lin; nw = w.wrench.ang; break;
      case ReferenceFrame::World: fw = w.wrench.lin; nw = w.wrench.ang - oMf.p.cross(fw); break;
    }
    const SimTK::MobilizedBodyIndex mi = tree.linkBody.at(model.bodyNames[fr.body]);
    const Vec3 origin = fromSim(tree.matter.getMobilizedBody(mi).getBodyOriginLocation(s));
    forces[mi] += SimTK::SpatialVec(toSim(nw + (oMf.p - origin).cross(fw)), toSim(fw));
  }
  return forces;
}

/// Simbody's generalized forces for u-dot under `forces` (its inverse dynamics), as dmc numbers.
VecX simbodyResidual(const SimbodyTree& tree, const SimTK::State& s, const SimTK::Vector_<SimTK::SpatialVec>& forces,
                     const SimTK::Vector& udot) {
  const int nu = s.getNU();
  SimTK::Vector res;
  tree.matter.calcResidualForceIgnoringConstraints(s, SimTK::Vector(nu, 0.0), forces, udot, res);
  VecX tau(nu);
  for (int i = 0; i < nu; ++i) tau[i] = res[i];
  return tau;
}

/// dmc's u-dot in Simbody's u (T maps dmc velocities to Simbody's u). The root's u-dot also carries the
/// rate of change of the local-to-ground velocity map: d/dt(R v_local) = R (a_local + w x v_local).
SimTK::Vector simbodyUdot(const Model& model, const StateMap& map, const SimTK::State& s, const MatX& T, const VecX& v,
                          const VecX& a) {
  VecX udot = T * a;
  if (model.hasFreeFlyer()) {
    const int iu = map.uIndex(0, s);
    const Vec3 vl = v.segment<3>(0), wl = v.segment<3>(3);
    udot.segment<3>(iu + 3) += T.block<3, 3>(iu + 3, 0) * wl.cross(vl);
  }
  SimTK::Vector u(static_cast<int>(udot.size()));
  for (int i = 0; i < u.size(); ++i) u[i] = udot[i];
  return u;
}

}  // namespace

DynamicsCheckResult checkDynamicsAgainstSimbody(const Model& model, const std::string& urdfPath, int samples,
                                                std::uint64_t seed) {
  const auto tree = buildSimbodyTree(urdfPath, model.hasFreeFlyer(), toSim(model.gravity));
  SimTK::State s = tree->system.getDefaultState();
  const int nu = s.getNU();
  if (nu != model.nv)
    throw DescriptionError(urdfPath + ": Simbody tree has " + std::to_string(nu) + " mobilities, dmc model " +
                             std::to_string(model.nv));
  const StateMap map(model, *tree);
  Data d(model);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  DynamicsCheckResult r;
  r.samples = samples;
  std::vector<FrameWrench> fext = wrenchFrames(model);
  for (int k = 0; k < samples; ++k) {
    const VecX q = randomConfiguration(model, rng);
    VecX v(model.nv), a(model.nv);
    for (int i = 0; i < model.nv; ++i) { v[i] = n01(rng); a[i] = n01(rng); }
    for (auto& w : fext) {
      w.wrench = Force(Vec3(n01(rng), n01(rng), n01(rng)) * 50.0, Vec3(n01(rng), n01(rng), n01(rng)) * 5.0);
      w.reference = static_cast<ReferenceFrame>(k % 3);
    }
    map.toSimbody(q, v, s);
    const MatX T = map.velocityMap(q, s);
    const SimTK::Vector udot = simbodyUdot(model, map, s, T, v, a);
    tree->system.realize(s, SimTK::Stage::Velocity);

    crba(model, d, q);
    keepWorst(r.massMatrix, relErr(d.M, T.transpose() * simbodyMassMatrix(*tree, s, nu) * T));
    // Inverse dynamics with gravity and external wrenches.
    forwardKinematics(model, d, q);
    const VecX tauRef = simbodyResidual(*tree, s, bodyForces(model, d, *tree, s, fext), udot);
    rnea(model, d, q, v, a, fext);
    keepWorst(r.inverseDynamics, relErr(d.tau, T.transpose() * tauRef));
    // Generalized gravity: residual at rest with gravity only.
    s.updU() = 0.0;
    tree->system.realize(s, SimTK::Stage::Velocity);
    const VecX gRef = simbodyResidual(*tree, s, tree->gravity->getBodyForces(s), SimTK::Vector(nu, 0.0));
    computeGeneralizedGravity(model, d, q);
    keepWorst(r.gravity, relErr(d.g, T.transpose() * gRef));
  }
  return r;
}

}  // namespace dmc::sim
