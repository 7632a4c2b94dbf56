#include "posture.hpp"

#include <dmc/errors.hpp>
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
  if (!std::isfinite(lowest)) throw DescriptionError("sittingConfiguration: no thigh or pelvis contact spheres");
  const double kneeX = d.oMi[m.bodyId("RLEG_LINK3")].p.x();
  const double front = table.topCenter.x() + table.size.x() / 2;
  q[0] += front + kneeOverhang - kneeX;
  q[1] += table.topCenter.y() - q[1];
  q[2] += table.topCenter.z() + clearance - lowest;

  // Hands on the table top beside the thighs: the upper arm pitched back by s, the elbow bent by -2 s so
  // the forearm comes forward again, the wrist pitched by s to keep the palm level; s by bisection so the
  // palm spheres rest `clearance` above the top. Skipped for a model without these joints.
  const bool arms = m.hasFrame("rarm_palm") && m.hasFrame("larm_palm");
  if (arms) {
    auto palmBottom = [&](double a) {
      for (const char* side : {"R", "L"}) {
        const std::string arm = std::string(side) + "ARM_JOINT";
        set(arm + "1", a);
        set(arm + "4", -2 * a);
        set(arm + "7", a);
      }
      forwardKinematics(m, d, q);
      double z = std::numeric_limits<double>::infinity();
      for (const auto& sp : m.contactSpheres)
        if (m.bodyNames[sp.body].find("ARM_LINK7") != std::string::npos)
          z = std::min(z, d.oMi[sp.body].act(sp.center).z() - sp.radius);
      return z;
    };
    const double target = table.topCenter.z() + clearance;
    double lo = 0.0, hi = 1.2;
    if (palmBottom(lo) < target && palmBottom(hi) > target) {
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (palmBottom(mid) < target ? lo : hi) = mid;
      }
      palmBottom(hi);
    } else {
      palmBottom(0.0);  // the hands already clear the table (or cannot reach it): arms straight
    }
  }
  return q;
}

}  // namespace dmc::sim
