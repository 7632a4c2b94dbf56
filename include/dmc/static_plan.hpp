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

#include <algorithm>
#include <string>
#include <vector>

namespace dmc {

/// The contacts' reference f_z: equal shares of `weight`, but no more than a contact's f_max (a weak limb's
/// max_normal_force); what a capped contact cannot take is shared equally by the others. The references
/// sum to the weight (the distribution holds the total at their sum) unless every contact is capped.
/// f_min is 5 % of the share.
inline void shareTheWeight(double weight, std::vector<DistributionContact>& dc) {
  std::vector<bool> capped(dc.size(), false);
  double left = weight;
  std::size_t open = dc.size();
  for (bool changed = true; changed && open > 0;) {  // at most one pass per contact
    changed = false;
    for (std::size_t i = 0; i < dc.size(); ++i)
      if (!capped[i] && dc[i].fzMax < left / static_cast<double>(open)) {
        capped[i] = changed = true;
        left -= dc[i].fzMax;
        --open;
      }
  }
  for (std::size_t i = 0; i < dc.size(); ++i) {
    dc[i].reference[2] = capped[i] ? dc[i].fzMax : left / static_cast<double>(open);
    dc[i].fzMin = std::min(0.05 * dc[i].reference[2], dc[i].fzMax);
  }
}

/// A static plan at q0 with the named contacts in contact, their wrenches balancing gravity (f_z, n_x, n_y
/// distributed around an equal share -- shareTheWeight --, ZMP under the CoM on the plane of the unsensed
/// contacts).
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
    // A repeat would get two shares of the weight that land on one contact's single wrench: weight lost.
    if (p.contacts[k].inContact) throw ConfigError("static plan: contact '" + name + "' is named twice");
    DistributionContact c;
    c.placement = d.oMf[m.contacts[k].frame];
    c.sizeX = m.contacts[k].size_x;
    c.sizeY = m.contacts[k].size_y;
    c.fzMax = m.contacts[k].limitFz(c.fzMax);
    dc.push_back(c);
    ids.push_back(k);
    p.contacts[k].inContact = true;
  }
  if (dc.empty()) throw ConfigError("static plan: no contact to hold the posture");
  double capacity = 0.0;
  for (const auto& c : dc) capacity += c.fzMax;
  if (!(capacity >= weight))
    throw ConfigError("static plan: the contacts' max_normal_force sum to " + std::to_string(capacity) +
                      " N, less than the weight " + std::to_string(weight) + " N");
  shareTheWeight(weight, dc);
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
