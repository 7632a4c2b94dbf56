#include "posture.hpp"

#include <dmc/dmc.hpp>

#include <limits>
#include <stdexcept>

namespace dmc::sim {

VecX sittingConfiguration(const Model& m, const TableParams& table, double clearance, double kneeOverhang) {
  VecX q = neutral(m);
  auto set = [&](const std::string& joint, double value) {
    q[m.idxQ[m.jointId(joint)]] = std::min(std::max(value, m.lowerPositionLimit[m.idxQ[m.jointId(joint)]]),
                                           m.upperPositionLimit[m.idxQ[m.jointId(joint)]]);
  };
  for (const char* side : {"R", "L"}) {
    const std::string leg = std::string(side) + "LEG_JOINT";
    set(leg + "2", -M_PI / 2);
    set(leg + "3", M_PI / 2);
  }
  Data d(m);
  forwardKinematics(m, d, q);
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& sp : m.contactSpheres) {
    const std::string& link = m.bodyNames[sp.body];
    if (link.find("LEG_LINK2") == std::string::npos && sp.body != 0) continue;  // thighs and pelvis only
    lowest = std::min(lowest, d.oMi[sp.body].act(sp.center).z() - sp.radius);
  }
  if (!std::isfinite(lowest)) throw std::runtime_error("sittingConfiguration: no thigh or pelvis contact spheres");
  const double kneeX = d.oMi[m.bodyId("RLEG_LINK3")].p.x();
  const double front = table.topCenter.x() + table.size.x() / 2;
  q[0] += front + kneeOverhang - kneeX;
  q[1] += table.topCenter.y() - q[1];
  q[2] += table.topCenter.z() + clearance - lowest;
  return q;
}

}  // namespace dmc::sim
