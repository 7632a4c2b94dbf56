#include "state_map.hpp"

#include <dmc/errors.hpp>

#include <stdexcept>

namespace dmc::sim {

StateMap::StateMap(const Model& model, const SimbodyTree& tree) : model_(model) {
  for (Index b = 0; b < model.nbodies; ++b) {
    SimTK::MobilizedBodyIndex mob = tree.root;
    if (b > 0) {
      const auto it = tree.jointBody.find(model.jointNames[b]);
      if (it == tree.jointBody.end())
        throw DescriptionError("Simbody tree has no joint '" + model.jointNames[b] + "' of model '" + model.name + "'");
      mob = it->second;
    }
    mobods_.push_back(&tree.matter.getMobilizedBody(mob));
  }
  const SimTK::State& s = tree.system.getDefaultState();
  for (Index b = 0; b < model.nbodies; ++b) {
    qIndex_.push_back(mobod(b).getFirstQIndex(s));
    uIndex_.push_back(mobod(b).getFirstUIndex(s));
  }
}

void StateMap::toSimbody(const VecX& q, const VecX& v, SimTK::State& s) const {
  for (Index b = 0; b < model_.nbodies; ++b) {
    const SimTK::MobilizedBody& mb = mobod(b);
    const int iq = model_.idxQ[b], iv = model_.idxV[b];
    if (model_.jointType[b] == JointType::FreeFlyer) {
      const Quat Q = Quat(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]).normalized();
      const Mat3 R = Q.toRotationMatrix();
      mb.setQToFitTransform(s, SimTK::Transform(SimTK::Rotation(SimTK::Quaternion(Q.w(), Q.x(), Q.y(), Q.z())),
                                                SimTK::Vec3(q[iq], q[iq + 1], q[iq + 2])));
      const Vec3 w = R * v.segment<3>(iv + 3), lin = R * v.segment<3>(iv);
      mb.setUToFitVelocity(s, SimTK::SpatialVec(SimTK::Vec3(w.x(), w.y(), w.z()), SimTK::Vec3(lin.x(), lin.y(), lin.z())));
    } else if (model_.isActuated(b)) {
      s.updQ()[qIndex(b)] = q[iq];
      s.updU()[uIndex(b)] = v[iv];
    }
  }
}

void StateMap::fromSimbody(const SimTK::State& s, VecX& q, VecX& v) const {
  const Eigen::Map<const VecX> sq = view(s.getQ()), su = view(s.getU());
  for (Index b = 0; b < model_.nbodies; ++b) {
    const int iq = model_.idxQ[b], iv = model_.idxV[b];
    if (model_.jointType[b] == JointType::FreeFlyer) {
      const SimTK::MobilizedBody& mb = mobod(b);
      const SimTK::Transform X = mb.getMobilizerTransform(s);
      const SimTK::Quaternion Qs = X.R().convertRotationToQuaternion();
      Quat Q(Qs[0], Qs[1], Qs[2], Qs[3]);
      q.segment<3>(iq) = Vec3(X.p()[0], X.p()[1], X.p()[2]);
      q.segment<4>(iq + 3) = Q.coeffs();
      const SimTK::SpatialVec V = mb.getMobilizerVelocity(s);
      const Mat3 R = Q.toRotationMatrix();
      v.segment<3>(iv + 3) = R.transpose() * Vec3(V[0][0], V[0][1], V[0][2]);
      v.segment<3>(iv) = R.transpose() * Vec3(V[1][0], V[1][1], V[1][2]);
    } else if (model_.isActuated(b)) {
      q[iq] = sq[qIndex(b)];
      v[iv] = su[uIndex(b)];
    }
  }
}

MatX StateMap::velocityMap(const VecX& q, const SimTK::State& s) const {
  MatX T = MatX::Zero(s.getNU(), model_.nv);
  for (Index b = 0; b < model_.nbodies; ++b) {
    const int iu = uIndex(b), iv = model_.idxV[b], iq = model_.idxQ[b];
    if (model_.jointType[b] == JointType::FreeFlyer) {
      const Mat3 R = Quat(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]).normalized().toRotationMatrix();
      T.block<3, 3>(iu, iv + 3) = R;
      T.block<3, 3>(iu + 3, iv) = R;
    } else if (model_.isActuated(b)) {
      T(iu, iv) = 1.0;
    }
  }
  return T;
}

}  // namespace dmc::sim
