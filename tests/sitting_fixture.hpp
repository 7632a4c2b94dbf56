// A sitting robot without the simulator, for the library's tests and benchmarks: the dmc_jaxon posture
// (thighs horizontal, shanks down, arms down) with its static plan on hands and thighs, and the
// measurements a perfect robot would give in it.
#pragma once

#include <dmc/online_system.hpp>
#include <dmc/rnea.hpp>
#include <dmc/static_plan.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace dmc::test {

inline VecX sittingLikeConfiguration(const Model& m) {
  VecX q = VecX::Zero(m.nq);
  q[6] = 1.0;  // identity quaternion (x, y, z, w)
  q[2] = 0.8;
  for (const char* j : {"RLEG_JOINT2", "LLEG_JOINT2"}) q[m.idxQ[m.jointId(j)]] = -M_PI / 2;
  for (const char* j : {"RLEG_JOINT3", "LLEG_JOINT3"}) q[m.idxQ[m.jointId(j)]] = M_PI / 2;
  return q;
}

inline const std::vector<std::string>& sittingContacts() {
  static const std::vector<std::string> c{"rarm_palm", "larm_palm", "rleg_thigh_back", "lleg_thigh_back"};
  return c;
}

/// What the sensors of a perfect, static robot executing the plan would read.
inline Measurement perfectMeasurement(const Model& m, const PlanSample& p) {
  Data d(m);
  std::vector<FrameWrench> w;
  for (std::size_t k = 0; k < m.contacts.size(); ++k)
    if (p.contacts[k].inContact)
      w.push_back({m.contacts[k].frame, Force(p.contacts[k].wrench.head<3>(), p.contacts[k].wrench.tail<3>()),
                   ReferenceFrame::Local});
  const VecX tau = rnea(m, d, p.q, p.v, p.a, w);
  forwardKinematics(m, d, p.q);
  updateFramePlacements(m, d);
  Measurement meas;
  const int na = m.numActuated();
  meas.q = p.q.tail(na);
  meas.dq = VecX::Zero(na);
  meas.tau = tau.tail(na);
  meas.forceSensors.assign(m.forceSensors.size(), Vec6::Zero());
  for (std::size_t k = 0; k < m.contacts.size(); ++k) {
    const ContactSurface& c = m.contacts[k];
    if (!c.sensed() || !p.contacts[k].inContact) continue;
    const SE3& X = d.oMf[c.frame];
    const SE3& S = d.oMf[m.forceSensors[c.sensor].frame];
    const Vec3 fw = X.R * p.contacts[k].wrench.head<3>();
    const Vec3 nw = X.R * p.contacts[k].wrench.tail<3>() + (X.p - S.p).cross(fw);
    meas.forceSensors[c.sensor] << S.R.transpose() * fw, S.R.transpose() * nw;
  }
  const Mat3 R = Quat(p.q[6], p.q[3], p.q[4], p.q[5]).toRotationMatrix();
  const Mat3 Rimu = R * m.frames[m.imus[0].frame].placement.R;
  meas.accel = Rimu.transpose() * (-m.gravity);
  meas.gyro.setZero();
  return meas;
}

}  // namespace dmc::test
