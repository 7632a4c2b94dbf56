// Inverse kinematics of frame placements by damped least squares over a chosen set of velocity
// coordinates (the others stay fixed): the keyframe motions and the planner place hands and feet with it.
// All scratch memory lives in an IkWorkspace, so a call whose sizes the workspace already has does not
// allocate (the planner builds thousands of plans, each of thousands of IK solves).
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

/// The scratch memory of inverseKinematics for one model, task count and coordinate count. Construct it
/// with the sizes of the calls it will serve; a call with other sizes resizes it first (that call
/// allocates, the ones after it with the same sizes do not).
struct IkWorkspace {
  // The factorization is always computed (here on an empty matrix): Eigen leaves an uncomputed LDLT's
  // members undefined, and copying the workspace would read them.
  IkWorkspace() { ldlt.compute(A); }
  IkWorkspace(const Model& m, std::size_t tasks, std::size_t dofs) : IkWorkspace() { fit(m, tasks, dofs); }

  /// Sizes every buffer for `tasks` tasks over `dofs` coordinates; a no-op when they already fit.
  void fit(const Model& m, std::size_t tasks, std::size_t dofs) {
    const Eigen::Index nt = static_cast<Eigen::Index>(6 * tasks), nd = static_cast<Eigen::Index>(dofs);
    const Eigen::Index ns = std::min(nt, nd);  // the damped system is solved in the smaller space
    if (J.rows() == nt && J.cols() == nd && v.size() == m.nv && ldlt.rows() == ns) return;
    J.resize(nt, nd);
    e.resize(nt);
    v.resize(m.nv);
    Jf.resize(6, m.nv);
    A.resize(ns, ns);
    y.resize(ns);
    dq.resize(nd);
    A.setIdentity();
    ldlt.compute(A);  // sizes the factorization's own storage
  }

  MatX J;     ///< weighted task Jacobian over the chosen coordinates (6 tasks x dofs)
  VecX e;     ///< weighted task error
  VecX v;     ///< the step as a full velocity (nv)
  Mat6X Jf;   ///< one frame's Jacobian (6 x nv)
  MatX A;     ///< J^T J or J J^T, damped
  VecX y;     ///< right side, then solution, of the damped system
  VecX dq;    ///< the step over the chosen coordinates
  Eigen::LDLT<MatX> ldlt;
};

/// Moves q (only its `dofs`, velocity indices) so that every task frame reaches its target. Damped least
/// squares with the damping lambda^2 (robust near singularities: it trades accuracy for bounded steps)
/// and a step limit of maxStep rad per iteration. Converged when the weighted error is below tolerance.
/// Allocation-free when `w` already has this call's sizes (IkWorkspace(m, tasks.size(), dofs.size())).
inline IkResult inverseKinematics(const Model& m, Data& d, IkWorkspace& w, VecX& q, const std::vector<IkTask>& tasks,
                                  const std::vector<Index>& dofs, int maxIterations = 100, double tolerance = 1e-7,
                                  double lambda = 1e-3, double maxStep = 0.2) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "inverseKinematics: q");
  for (const IkTask& t : tasks) DMC_CHECK_ARGUMENT_INDEX(t.frame, m.frames.size(), "inverseKinematics: tasks[].frame");
  for (Index dof : dofs) DMC_CHECK_ARGUMENT_INDEX(dof, m.nv, "inverseKinematics: dofs[]");
  IkResult r;
  if (dofs.empty() || tasks.empty()) return r;  // nothing to move, or nothing to reach
  w.fit(m, tasks.size(), dofs.size());
  const Eigen::Index nt = w.J.rows(), nd = w.J.cols();
  for (r.iterations = 0; r.iterations <= maxIterations; ++r.iterations) {
    computeJointJacobians(m, d, q);
    updateFramePlacements(m, d);
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const IkTask& k = tasks[t];
      const SE3& X = d.oMf[k.frame];
      const Eigen::Index row = static_cast<Eigen::Index>(6 * t);
      w.e.segment<3>(row) = k.positionWeight * (k.target.p - X.p);
      w.e.segment<3>(row + 3) = k.orientationWeight * log3(k.target.R * X.R.transpose());
      w.Jf.setZero();
      getFrameJacobian(m, d, k.frame, ReferenceFrame::WorldAligned, w.Jf);
      for (Eigen::Index c = 0; c < nd; ++c) {
        const Index dof = dofs[static_cast<std::size_t>(c)];
        w.J.block<3, 1>(row, c) = k.positionWeight * w.Jf.block<3, 1>(0, dof);
        w.J.block<3, 1>(row + 3, c) = k.orientationWeight * w.Jf.block<3, 1>(3, dof);
      }
    }
    r.error = w.e.norm();
    if (r.error < tolerance) {
      r.converged = true;
      break;
    }
    if (r.iterations == maxIterations) break;
    // dq = J^T (J J^T + lambda^2 I)^-1 e = (J^T J + lambda^2 I)^-1 J^T e, in the smaller of the two spaces.
    if (nd <= nt) {
      w.A.noalias() = w.J.transpose() * w.J;
      w.A.diagonal().array() += lambda * lambda;
      w.y.noalias() = w.J.transpose() * w.e;
      w.ldlt.compute(w.A);
      w.dq = w.ldlt.solve(w.y);
    } else {
      w.A.noalias() = w.J * w.J.transpose();
      w.A.diagonal().array() += lambda * lambda;
      w.ldlt.compute(w.A);
      w.y = w.ldlt.solve(w.e);
      w.dq.noalias() = w.J.transpose() * w.y;
    }
    const double big = w.dq.cwiseAbs().maxCoeff();
    if (big > maxStep) w.dq *= maxStep / big;
    w.v.setZero();
    for (Eigen::Index c = 0; c < nd; ++c) w.v[dofs[static_cast<std::size_t>(c)]] = w.dq[c];
    integrate(m, q, w.v, q);
  }
  return r;
}

/// The velocity indices of the one-degree-of-freedom joints between `frame`'s body and the root (exclusive).
inline std::vector<Index> chainDofs(const Model& m, Index frame, Index stopBody = 0) {
  std::vector<Index> out;
  for (Index b = m.frames[frame].body; b > 0 && b != stopBody; b = m.parent[b])
    if (m.isActuated(b)) out.push_back(m.idxV[b]);
  return out;
}

}  // namespace dmc
