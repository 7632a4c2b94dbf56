#include "posture.hpp"

#include <dmc/errors.hpp>
#include <dmc/dmc.hpp>

#include <algorithm>
#include <limits>

namespace dmc::sim {
namespace {

/// Joint value clamped into the joint's position limits.
void setJoint(const Model& m, VecX& q, Index body, double value) {
  const int i = m.idxQ[body];
  q[i] = std::min(std::max(value, m.lowerPositionLimit[i]), m.upperPositionLimit[i]);
}

/// The lowest point of the contact spheres on `bodies` (world z) at the placements in d.
double lowestSphere(const Model& m, const Data& d, const std::vector<Index>& bodies) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& sp : m.contactSpheres)
    if (std::find(bodies.begin(), bodies.end(), sp.body) != bodies.end())
      lowest = std::min(lowest, d.oMi[sp.body].act(sp.center).z() - sp.radius);
  return lowest;
}

/// The hands on the table top: joint = coefficient * s + offset for every reach joint, s by bisection in the
/// posture's range so the hands' lowest sphere rests `clearance` above the top; s = 0 (the posture's own
/// arm joints) when the hands already clear the top or cannot reach it.
void reachTable(const Model& m, const NamedPosture::Reach& reach, double top, VecX& q) {
  Data d(m);
  auto handBottom = [&](double s) {
    // (no offset: the product alone, so a zero coefficient keeps the sign of zero it always had)
    for (const auto& j : reach.joints) setJoint(m, q, j.body, j.offset == 0.0 ? j.value * s : j.value * s + j.offset);
    forwardKinematics(m, d, q);
    return lowestSphere(m, d, reach.bodies);
  };
  double lo = reach.lo, hi = reach.hi;
  if (handBottom(lo) < top && handBottom(hi) > top) {
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (handBottom(mid) < top ? lo : hi) = mid;
    }
    handBottom(hi);
  } else {
    handBottom(0.0);
  }
}

}  // namespace

const NamedPosture& posture(const Model& m, const std::string& name) {
  return m.postures[m.id(Model::NameKind::Posture, name)];
}

VecX sittingConfiguration(const Model& m, const NamedPosture& p, const TableParams& table, double clearance) {
  if (p.seatBodies.empty() || p.overhangFrame == kInvalidIndex)
    throw DescriptionError("model '" + m.name + "': posture '" + p.name +
                           "' is not a table posture (it needs `seat` and `overhang_link`)");
  VecX q = neutral(m);
  for (const auto& j : p.joints) setJoint(m, q, j.body, j.value);
  Data d(m);
  forwardKinematics(m, d, q);
  std::vector<Index> seat = p.seatBodies;
  seat.push_back(0);  // the root's spheres (the buttocks) rest on the top too
  const double lowest = lowestSphere(m, d, seat);
  if (!std::isfinite(lowest))
    throw DescriptionError("model '" + m.name + "': posture '" + p.name + "': no contact spheres on its seat links");
  updateFramePlacements(m, d);
  const double front = table.topCenter.x() + table.size.x() / 2;
  q[0] += front + p.overhang - d.oMf[p.overhangFrame].p.x();
  q[1] += table.topCenter.y() - q[1];
  q[2] += table.topCenter.z() + clearance - lowest;
  if (!p.reach.bodies.empty()) reachTable(m, p.reach, table.topCenter.z() + clearance, q);
  return q;
}

}  // namespace dmc::sim
