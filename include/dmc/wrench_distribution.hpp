// Contact-wrench distribution (Fukazawa et al., eqs. 2-5, after Nozawa): over every contact in the plan,
// sensed and unsensed alike,
//
//   minimize   sum_k (w_k - w_ref,k)^T W_k (w_k - w_ref,k)
//   subject to S_f sum_k f_k = S_f sum_k f_ref,k                        (total force, selected rows)
//              S_m sum_k (p_k - p*_zmp) x f_k + n_k = 0                  (moment about the modified ZMP)
//              the contact wrench cone (ContactWrenchCone: friction pyramid, CoP inside the contact
//              rectangle, torsion, f_min <= f_z <= f_max)                            (per contact)
//
// Wrenches are in each contact's own frame (z: the contact normal, into the robot; n about the frame
// origin); the equalities are in world axes. Only the components selected in `components` are decision
// variables; the others stay at their reference values (the paper distributes f_z, n_x, n_y, the default).
// A contact that is about to break gets a falling f_max from the plan (and f_min = 0), so the QP sheds its
// load smoothly instead of dropping it in one cycle.
//
// If the constraints cannot all hold, they give way in order of what matters to the body. The modified ZMP
// outside what the contacts can realize: the moment rows move into the objective with a large weight and
// the QP is solved again with the total force still an equality -- the weight is carried, and the ZMP comes
// as close as the limits allow (trading force for moment would let the body sink to move the ZMP). The total
// force beyond what the limits allow (a contact forced above its f_max): the force rows join the objective
// too. If that fails (a contact's own limits contradict each other or its fixed components, e.g. a
// planned tangential force beyond mu f_max), the output is the reference wrenches clipped to each contact's
// limits: f_z into [f_min, f_max], then f_x, f_y, n_x, n_y, n_z into the friction pyramid, CoP rectangle
// and torsion bound that f_z allows (all six components: a fallback wrench must be one the contact can
// carry). The status says which happened. No heap allocation after construction.
#pragma once

#include "config_check.hpp"
#include "contact_wrench_cone.hpp"
#include "qp.hpp"
#include "spatial.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace dmc {

struct DistributionContact {
  SE3 placement;                  ///< contact frame in the world
  Vec6 reference = Vec6::Zero();  ///< planned wrench, contact frame [f; n]
  double sizeX = 0.1, sizeY = 0.1;///< rectangle's full sides, m
  double friction = 0.5;          ///< Coulomb coefficient of the pyramid
  double fzMin = 0.0, fzMax = 5000.0;  ///< N
  Vec6 weight = (Vec6() << 1, 1, 1, 100, 100, 100).finished();  ///< W_k diagonal (per N^2, per (N m)^2)
};

enum class DistributionStatus {
  Optimal,        ///< every constraint holds
  MomentRelaxed,  ///< the ZMP rows could not hold with the limits: the total force held, the best moment
                  ///< in the least-squares sense
  ForceRelaxed,   ///< the total force could not hold with the limits either: force and moment both least squares
  Fallback,       ///< no QP solution: reference wrenches clipped to the limits
  InvalidInput,
};

inline const char* toString(DistributionStatus s) {
  switch (s) {
    case DistributionStatus::Optimal: return "optimal";
    case DistributionStatus::MomentRelaxed: return "moment-relaxed";
    case DistributionStatus::ForceRelaxed: return "force-relaxed";
    case DistributionStatus::Fallback: return "fallback";
    case DistributionStatus::InvalidInput: return "invalid-input";
  }
  return "?";
}

struct DistributionConfig {
  std::array<bool, 6> components{false, false, true, true, true, false};  ///< decision components per contact
  std::array<bool, 3> forceRows{false, false, true};   ///< S_f: world x, y, z
  std::array<bool, 3> momentRows{true, true, false};   ///< S_m: world x, y, z about p*_zmp
  double relaxedMomentWeight = 1e6;                    ///< per (N m)^2 (and per N^2 for relaxed force rows)
  bool warmStart = true;

  /// Throws ConfigError naming the first bad field, its rule, unit and value.
  void check() const {
    config_check::Fields("DistributionConfig").positive({{"relaxedMomentWeight", relaxedMomentWeight, "per (N m)^2"}});
  }
};

class WrenchDistributor {
 public:
  WrenchDistributor(int maxContacts, const DistributionConfig& c = {})
      : c_(c), maxContacts_(maxContacts), nv_(0), qp_(6 * maxContacts, 6, 12 * maxContacts) {
    c_.check();
    for (bool b : c_.components) perContact_ += b ? 1 : 0;
    const int n = perContact_ * maxContacts;
    H_ = MatX::Zero(n, n);
    g_ = VecX::Zero(n);
    x_ = VecX::Zero(n);
    Aeq_ = MatX::Zero(6, n);
    beq_ = VecX::Zero(6);
    Cin_ = MatX::Zero(12 * maxContacts, n);
    din_ = VecX::Zero(12 * maxContacts);
    qp_.setWarmStart(c_.warmStart);
  }

  const DistributionConfig& config() const { return c_; }
  const QpSolver& qp() const { return qp_; }
  int iterations() const { return qp_.iterations(); }

  /// Distributes. `out[k]` receives contact k's wrench in its frame (all six components). Never allocates.
  /// InvalidInput (a non-finite target, a contact with a non-finite or negative field): `out` still gets
  /// the Fallback's clipped references for every contact whose own fields are valid and zero for the others
  /// (unless count is outside [0, maxContacts], when there is nothing to write), so a caller never reads a
  /// previous step's wrenches.
  DistributionStatus solve(const DistributionContact* contacts, int count, const Vec3& zmpTarget, Vec6* out) {
    if (count < 0 || count > maxContacts_) return status_ = DistributionStatus::InvalidInput;
    bool valid = zmpTarget.allFinite();
    for (int k = 0; k < count; ++k) valid = valid && isValid(contacts[k]);
    if (!valid) {
      for (int k = 0; k < count; ++k) out[k] = isValid(contacts[k]) ? cone(contacts[k]).clip(contacts[k].reference) : Vec6::Zero();
      return status_ = DistributionStatus::InvalidInput;
    }
    if (count == 0) return status_ = DistributionStatus::Optimal;
    nv_ = perContact_ * count;
    build(contacts, count, zmpTarget);
    auto H = H_.topLeftCorner(nv_, nv_);
    auto g = g_.head(nv_);
    auto x = x_.head(nv_);
    auto A = Aeq_.topLeftCorner(neq_, nv_);
    auto b = beq_.head(neq_);
    auto C = Cin_.topLeftCorner(nin_, nv_);
    auto d = din_.head(nin_);
    status_ = DistributionStatus::Optimal;
    if (qp_.solve(H, g, A, b, C, d, x) != QpStatus::Optimal) {
      status_ = DistributionStatus::MomentRelaxed;
      if (relaxRows(nforce_, neq_) != QpStatus::Optimal) {
        status_ = DistributionStatus::ForceRelaxed;
        if (relaxRows(0, nforce_) != QpStatus::Optimal) status_ = DistributionStatus::Fallback;
      }
    }
    for (int k = 0; k < count; ++k) {
      Vec6 w = contacts[k].reference;
      if (status_ != DistributionStatus::Fallback) {
        int j = 0;
        for (int i = 0; i < 6; ++i)
          if (c_.components[i]) w[i] = x[perContact_ * k + j++];
        out[k] = w;
      } else {
        out[k] = cone(contacts[k]).clip(w);
      }
    }
    return status_;
  }

  DistributionStatus status() const { return status_; }

 private:
  /// Equality rows [from, to) join the objective as penalties (relaxedMomentWeight); the QP is solved again
  /// with the rows before `from` still equalities (the rows from `to` on are penalties already). Rows are
  /// the force rows first, then the moment rows (build()).
  QpStatus relaxRows(int from, int to) {
    auto H = H_.topLeftCorner(nv_, nv_);
    auto g = g_.head(nv_);
    const auto A = Aeq_.topLeftCorner(neq_, nv_);
    for (int r = from; r < to; ++r) {
      H.noalias() += 2.0 * c_.relaxedMomentWeight * A.row(r).transpose() * A.row(r);
      g.noalias() -= 2.0 * c_.relaxedMomentWeight * beq_[r] * A.row(r).transpose();
    }
    auto x = x_.head(nv_);
    return qp_.solve(H, g, Aeq_.topLeftCorner(from, nv_), beq_.head(from), Cin_.topLeftCorner(nin_, nv_), din_.head(nin_), x);
  }

  /// The fields solve() needs: finite reference and position, non-negative limits (NaN fails), positive
  /// finite weights.
  static bool isValid(const DistributionContact& c) {
    return c.reference.allFinite() && c.placement.p.allFinite() && c.fzMax >= 0 && c.friction >= 0 && c.sizeX >= 0 &&
           c.sizeY >= 0 && c.weight.allFinite() && c.weight.minCoeff() > 0;
  }

  /// Contact c's limits (f_min taken as at least 0).
  static ContactWrenchCone cone(const DistributionContact& c) {
    return {c.friction, c.sizeX, c.sizeY, std::max(0.0, c.fzMin), c.fzMax};
  }

  /// Column of component i of contact k, or -1 when it is not a variable.
  int col(int k, int i) const {
    if (!c_.components[i]) return -1;
    int j = 0;
    for (int a = 0; a < i; ++a) j += c_.components[a] ? 1 : 0;
    return perContact_ * k + j;
  }

  void build(const DistributionContact* cs, int count, const Vec3& p) {
    H_.topLeftCorner(nv_, nv_).setZero();
    Aeq_.topRows(6).setZero();
    beq_.setZero();
    Cin_.topRows(12 * count).setZero();
    din_.setZero();
    // Objective: (x - x_ref)^T W (x - x_ref) -> H = 2W, g = -2 W x_ref.
    for (int k = 0; k < count; ++k)
      for (int i = 0; i < 6; ++i) {
        const int j = col(k, i);
        if (j < 0) continue;
        H_(j, j) = 2.0 * cs[k].weight[i];
        g_[j] = -2.0 * cs[k].weight[i] * cs[k].reference[i];
      }
    // Equalities, world axes. Total force row r: sum_k (R_k f_k)_r = sum_k (R_k f_ref,k)_r. Moment row r:
    // sum_k ((p_k - p) x R_k f_k + R_k n_k)_r = 0. Fixed (non-variable) components go to the right side.
    neq_ = nforce_ = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (int r = 0; r < 3; ++r) {
        if (!(pass == 0 ? c_.forceRows[r] : c_.momentRows[r])) continue;
        double rhs = 0.0;
        for (int k = 0; k < count; ++k) {
          const Mat3& R = cs[k].placement.R;
          const Mat3 Sx = skew(cs[k].placement.p - p);
          // Row r of the map from the local wrench [f; n] to the world force (pass 0) or moment (pass 1).
          Eigen::Matrix<double, 1, 6> row;
          if (pass == 0) row << R.row(r), Eigen::RowVector3d::Zero();
          else row << (Sx * R).row(r), R.row(r);
          for (int i = 0; i < 6; ++i) {
            const int j = col(k, i);
            if (j >= 0) Aeq_(neq_, j) = row[i];
            else rhs -= row[i] * cs[k].reference[i];
          }
          if (pass == 0) rhs += row.dot(cs[k].reference);  // S_f sum f_ref
        }
        beq_[neq_++] = rhs;
        if (pass == 0) nforce_ = neq_;
      }
    // Per-contact limits in the contact frame: each row a^T w <= d of the contact's cone, on the full local
    // wrench, with the fixed components moved to the right side.
    nin_ = 0;
    for (int k = 0; k < count; ++k) {
      const DistributionContact& c = cs[k];
      cone(c).forEachRow([&](const Vec6& a, double dd) {
        bool any = false;
        double rhs = dd;
        for (int i = 0; i < 6; ++i) {
          const int j = col(k, i);
          if (j >= 0) { Cin_(nin_, j) = a[i]; any = any || a[i] != 0.0; }
          else rhs -= a[i] * c.reference[i];
        }
        if (!any) return;  // nothing to decide: a fixed component's limit is the plan's business
        din_[nin_++] = rhs;
      });
    }
  }

  DistributionConfig c_;
  int maxContacts_, nv_, perContact_ = 0, neq_ = 0, nforce_ = 0, nin_ = 0;  ///< nforce_: the force rows, first
  QpSolver qp_;
  MatX H_, Aeq_, Cin_;
  VecX g_, x_, beq_, din_;
  DistributionStatus status_ = DistributionStatus::Optimal;
};

}  // namespace dmc
