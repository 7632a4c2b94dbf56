// A static plan: hold a posture with given contacts, their wrenches distributed once so that they balance
// gravity (f_z, n_x, n_y around an equal share, the ZMP under the centre of mass on the plane of the
// unsensed contacts, else of the sensed ones). The simplest plan OnlineSystem can run, and the start and end
// of every planned motion.
#pragma once

#include "center_of_mass.hpp"
#include "forward_kinematics.hpp"
#include "online_system.hpp"
#include "wrench_distribution.hpp"
#include "zmp.hpp"

#include <string>
#include <vector>

namespace dmc {

/// A static plan at q0 with the named contacts in contact, their wrenches balancing gravity (f_z, n_x, n_y
/// distributed around an equal share, ZMP under the CoM on the plane of the unsensed contacts).
inline PlanSample staticPlan(const Model& m, const VecX& q0, const std::vector<std::string>& contacts) {
  PlanSample p;
  p.q = q0;
  p.v = VecX::Zero(m.nv);
  p.a = VecX::Zero(m.nv);
  p.contacts.assign(m.contacts.size(), PlanContact{});
  Data d(m);
  forwardKinematics(m, d, q0);
  updateFramePlacements(m, d);
  const Vec3 com = centerOfMass(m, d, q0);
  const double weight = -m.totalMass() * m.gravity.z();
  std::vector<DistributionContact> dc;
  std::vector<Index> ids;
  for (const auto& name : contacts) {
    const Index k = m.contactId(name);
    DistributionContact c;
    c.placement = d.oMf[m.contacts[k].frame];
    c.sizeX = m.contacts[k].size_x;
    c.sizeY = m.contacts[k].size_y;
    c.reference[2] = weight / static_cast<double>(contacts.size());
    c.fzMin = 0.05 * c.reference[2];
    dc.push_back(c);
    ids.push_back(k);
    p.contacts[k].inContact = true;
  }
  WrenchDistributor dist(static_cast<int>(dc.size()));
  std::vector<Vec6> out(dc.size());
  const double h = zmpPlaneHeight(m, d, [&](std::size_t k) { return p.contacts[k].inContact; });
  const Vec3 target(com.x(), com.y(), h);
  const DistributionStatus st = dist.solve(dc.data(), static_cast<int>(dc.size()), target, out.data());
  if (st != DistributionStatus::Optimal)
    throw ConfigError(std::string("static plan: the contacts cannot hold the posture (") + toString(st) + ")");
  for (std::size_t i = 0; i < ids.size(); ++i) p.contacts[ids[i]].wrench = out[i];
  return p;
}

}  // namespace dmc
