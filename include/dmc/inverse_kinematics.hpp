// Inverse kinematics of frame placements by damped least squares over a chosen set of velocity
// coordinates (the others stay fixed): the keyframe motions and the planner place hands and feet with it.
// Offline use (motion generation): it allocates.
#pragma once

#include <dmc/configuration.hpp>
#include <dmc/jacobian.hpp>

#include <Eigen/Cholesky>

#include <vector>

namespace dmc {

/// One frame to place. The error is [p_target - p; log(R_target R^T)] in world axes, scaled by the weights.
struct IkTask {
  Index frame = -1;
  SE3 target;
  double positionWeight = 1.0;     ///< per m
  double orientationWeight = 0.3;  ///< per rad (a 0.3 m lever: a radian counts like 30 cm)
};

struct IkResult {
  bool converged = false;
  int iterations = 0;
  double error = 0.0;  ///< weighted error norm at the end
};

/// Moves q (only its `dofs`, velocity indices) so that every task frame reaches its target. Damped least
/// squares with the damping lambda^2 (robust near singularities: it trades accuracy for bounded steps)
/// and a step limit of maxStep rad per iteration. Converged when the weighted error is below tolerance.
inline IkResult inverseKinematics(const Model& m, Data& d, VecX& q, const std::vector<IkTask>& tasks,
                                  const std::vector<Index>& dofs, int maxIterations = 100, double tolerance = 1e-7,
                                  double lambda = 1e-3, double maxStep = 0.2) {
  const Eigen::Index nt = static_cast<Eigen::Index>(6 * tasks.size());
  const Eigen::Index nd = static_cast<Eigen::Index>(dofs.size());
  MatX J(nt, nd);
  VecX e(nt), v = VecX::Zero(m.nv);
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jf(6, m.nv);
  IkResult r;
  if (nd == 0 || tasks.empty()) return r;  // nothing to move, or nothing to reach
  for (r.iterations = 0; r.iterations <= maxIterations; ++r.iterations) {
    computeJointJacobians(m, d, q);
    updateFramePlacements(m, d);
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const IkTask& k = tasks[t];
      const SE3& X = d.oMf[k.frame];
      const Eigen::Index row = static_cast<Eigen::Index>(6 * t);
      e.segment<3>(row) = k.positionWeight * (k.target.p - X.p);
      e.segment<3>(row + 3) = k.orientationWeight * log3(k.target.R * X.R.transpose());
      Jf.setZero();
      getFrameJacobian(m, d, k.frame, ReferenceFrame::WorldAligned, Jf);
      for (Eigen::Index c = 0; c < nd; ++c) {
        J.block<3, 1>(row, c) = k.positionWeight * Jf.block<3, 1>(0, dofs[static_cast<std::size_t>(c)]);
        J.block<3, 1>(row + 3, c) = k.orientationWeight * Jf.block<3, 1>(3, dofs[static_cast<std::size_t>(c)]);
      }
    }
    r.error = e.norm();
    if (r.error < tolerance) {
      r.converged = true;
      break;
    }
    if (r.iterations == maxIterations) break;
    // dq = J^T (J J^T + lambda^2 I)^-1 e, in the smaller of the two spaces.
    VecX dq;
    if (nd <= nt) {
      MatX A = J.transpose() * J;
      A.diagonal().array() += lambda * lambda;
      dq = A.ldlt().solve(J.transpose() * e);
    } else {
      MatX A = J * J.transpose();
      A.diagonal().array() += lambda * lambda;
      dq = J.transpose() * A.ldlt().solve(e);
    }
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > maxStep) dq *= maxStep / big;
    v.setZero();
    for (Eigen::Index c = 0; c < nd; ++c) v[dofs[static_cast<std::size_t>(c)]] = dq[c];
    q = integrate(m, q, v);
  }
  return r;
}

/// The velocity indices of the one-degree-of-freedom joints between `frame`'s body and the root (exclusive).
inline std::vector<Index> chainDofs(const Model& m, Index frame, Index stopBody = 0) {
  std::vector<Index> out;
  for (Index b = m.frames[frame].body; b > 0 && b != stopBody; b = m.parent[b])
    if (m.jointNv[b] == 1) out.push_back(m.idxV[b]);
  return out;
}

}  // namespace dmc
