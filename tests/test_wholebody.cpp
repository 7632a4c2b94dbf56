// The whole-body layer's pieces against analytic cases and brute force: multi-contact ZMP (eq. 1), the
// support region, the LIPM stabilizer, and the contact-wrench distribution (eqs. 2-5).
#include "test_support.hpp"

#include <dmc/attitude_estimator.hpp>
#include <dmc/compliance_control.hpp>
#include <dmc/configuration.hpp>
#include <dmc/contact_wrench_cone.hpp>
#include <dmc/forward_kinematics.hpp>
#include <dmc/inverse_kinematics.hpp>
#include <dmc/lipm_stabilizer.hpp>
#include <dmc/support_polygon.hpp>
#include <dmc/wrench_distribution.hpp>
#include <dmc/zmp.hpp>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

using namespace dmc;

TEST(Zmp, HandComputedMultiContactCases) {
  // Two vertical forces on the plane z = 0: the ZMP is their force-weighted mean.
  ZmpAccumulator a;
  a.add(Vec3(0.1, 0.2, 0.0), Vec3(0, 0, 300), Vec3::Zero());
  a.add(Vec3(-0.3, 0.0, 0.0), Vec3(0, 0, 100), Vec3::Zero());
  Vec3 z;
  ASSERT_TRUE(a.zmp(0.0, 1.0, z));
  EXPECT_NEAR(z.x(), (0.1 * 300 - 0.3 * 100) / 400, 1e-15);
  EXPECT_NEAR(z.y(), 0.2 * 300 / 400, 1e-15);
  // A contact moment shifts it: n_y = -0.05 * 400 about the origin moves it to x = +0.05.
  ZmpAccumulator b;
  b.add(Vec3::Zero(), Vec3(0, 0, 400), Vec3(0, -20, 0));
  ASSERT_TRUE(b.zmp(0.0, 1.0, z));
  EXPECT_NEAR(z.x(), 0.05, 1e-15);
  // Sensed hands high up plus thighs lower, with horizontal forces: check eq. 1 itself on the result, and
  // a hand-computed value. Hand at (0.3, 0.25, 0.7) pushing (10, 0, 80); thigh at (0.1, -0.1, 0.6) with
  // (0, -5, 500) and a moment (2, 0, 1); plane z = 0.6.
  ZmpAccumulator c;
  const Vec3 ph(0.3, 0.25, 0.7), fh(10, 0, 80), pt(0.1, -0.1, 0.6), ft(0, -5, 500), nt(2, 0, 1);
  c.add(ph, fh, Vec3::Zero());
  c.add(pt, ft, nt);
  double nz = 0;
  ASSERT_TRUE(c.zmp(0.6, 1.0, z, &nz));
  const Vec3 m = (ph - z).cross(fh) + (pt - z).cross(ft) + nt;
  EXPECT_NEAR(m.x(), 0.0, 1e-12);
  EXPECT_NEAR(m.y(), 0.0, 1e-12);
  EXPECT_NEAR(m.z(), nz, 1e-12);
  // By hand: F = (10, -5, 580); N_y about the plane point: p_x = (h F_x - N_y) / F_z.
  const double Ny = (ph.cross(fh) + pt.cross(ft) + nt).y(), Nx = (ph.cross(fh) + pt.cross(ft) + nt).x();
  EXPECT_NEAR(z.x(), (0.6 * 10 - Ny) / 580, 1e-15);
  EXPECT_NEAR(z.y(), (Nx + 0.6 * -5) / 580, 1e-15);
  // No support, no ZMP; NaN is refused.
  ZmpAccumulator air;
  air.add(Vec3::Zero(), Vec3(0, 0, 0.5), Vec3::Zero());
  Vec3 keep(7, 7, 7);
  EXPECT_FALSE(air.zmp(0.0, 1.0, keep));
  EXPECT_EQ(keep, Vec3(7, 7, 7));
  air.add(Vec3::Zero(), Vec3(0, 0, NAN), Vec3::Zero());
  EXPECT_FALSE(air.zmp(0.0, 1e-3, keep));
}

// The paper's height rule: touching unsensed contacts (the thighs), else touching sensed ones, else 0; an
// explicit list overrides while one of its contacts touches.
TEST(Zmp, PlaneHeightFollowsThePapersRule) {
  const Model& m = test::dmcJaxon();
  Data d(m);
  std::mt19937_64 rng(3);
  const VecX q = randomConfiguration(m, rng);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  auto z = [&](const char* n) { return d.oMf[m.contacts[m.contactId(n)].frame].p.z(); };
  std::vector<bool> touch(m.contacts.size(), false);
  auto set = [&](std::initializer_list<const char*> names) {
    std::fill(touch.begin(), touch.end(), false);
    for (const char* n : names) touch[m.contactId(n)] = true;
  };
  auto h = [&](const std::vector<int>& list = {}) {
    return zmpPlaneHeight(m, d, [&](std::size_t k) { return bool(touch[k]); }, list);
  };
  set({"rarm_palm", "larm_palm", "rleg_thigh_back", "lleg_thigh_back"});
  EXPECT_EQ(h(), (z("rleg_thigh_back") + z("lleg_thigh_back")) / 2);
  set({"rarm_palm", "rleg_thigh_back"});
  EXPECT_EQ(h(), z("rleg_thigh_back"));
  set({"rarm_palm", "larm_palm"});
  EXPECT_EQ(h(), (z("rarm_palm") + z("larm_palm")) / 2);
  set({});
  EXPECT_EQ(h(), 0.0);
  const std::vector<int> palm{static_cast<int>(m.contactId("rarm_palm"))};
  set({"rarm_palm", "rleg_thigh_back"});
  EXPECT_EQ(h(palm), z("rarm_palm"));
  set({"rleg_thigh_back"});
  EXPECT_EQ(h(palm), z("rleg_thigh_back"));  // the listed contact does not touch: the rule
}

// The cone's rows and its clip agree: a clipped wrench satisfies every row, and one inside is kept.
TEST(ContactWrenchCone, ClipSatisfiesTheRows) {
  const ContactWrenchCone cone{0.5, 0.2, 0.1, 10.0, 400.0};
  std::mt19937_64 rng(5);
  int kept = 0;
  for (int t = 0; t < 200; ++t) {
    const Vec6 w = test::randomVector(6, rng, 60.0) + Vec6(0, 0, 200, 0, 0, 0);
    const Vec6 c = cone.clip(w);
    bool inside = true;
    int rows = 0;
    cone.forEachRow([&](const Vec6& a, double dd) {
      EXPECT_LE(a.dot(c), dd + 1e-9) << "row " << rows;
      inside = inside && a.dot(w) <= dd;
      ++rows;
    });
    EXPECT_EQ(rows, ContactWrenchCone::kRows);
    if (inside) {
      EXPECT_EQ(c, w);
      ++kept;
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_DOUBLE_EQ(cone.torsionCoefficient(), 0.5 * 0.05);
}

TEST(SupportPolygon, HullContainmentAndProjection) {
  SupportPolygon<16> s;
  s.addRectangle(SE3(Mat3::Identity(), Vec3(0, 0.2, 0)), 0.2, 0.1);   // x in [-0.1, 0.1], y in [0.15, 0.25]
  s.addRectangle(SE3(Mat3::Identity(), Vec3(0, -0.2, 0)), 0.2, 0.1);  // y in [-0.25, -0.15]
  EXPECT_EQ(s.hull(), 4);
  EXPECT_TRUE(s.contains(0.0, 0.0));
  EXPECT_FALSE(s.contains(0.2, 0.0));
  double x = 0.3, y = 0.1;
  ASSERT_TRUE(s.project(x, y));
  EXPECT_NEAR(x, 0.1, 1e-12);
  EXPECT_NEAR(y, 0.1, 1e-12);
  x = 0.3;
  y = 0.0;
  s.project(x, y, 0.02);  // with a margin: 2 cm inside the edge x = 0.1
  EXPECT_NEAR(x, 0.08, 1e-12);
  EXPECT_NEAR(y, 0.0, 1e-12);
  x = 0.0;
  y = 0.05;
  s.project(x, y, 0.02);  // inside, away from the boundary: unchanged
  EXPECT_EQ(x, 0.0);
  EXPECT_EQ(y, 0.05);
  SupportPolygon<4> full;
  EXPECT_TRUE(full.addRectangle(SE3::Identity(), 1, 1));
  EXPECT_FALSE(full.addRectangle(SE3::Identity(), 1, 1));  // capacity reached: refused, not overrun
}

TEST(LipmStabilizer, ModifiesTheZmpAgainstTheErrorsAndStaysInTheSupport) {
  LipmStabilizerConfig c;
  LipmStabilizer st(c);
  SupportPolygon<8> s;
  s.addRectangle(SE3::Identity(), 0.6, 0.6);
  const Vec3 ref(0, 0, 0), zero = Vec3::Zero();
  // CoM 1 cm ahead of its reference: the ZMP moves ahead by -k1 * 1 cm to push it back.
  Vec3 zm = ref;
  auto out = st.update(ref, zero, ref, Vec3(0.01, 0, 0), zero, &zm, s);
  EXPECT_NEAR(out.modifiedZmp.x(), -c.k1 * 0.01, 1e-12);
  EXPECT_NEAR(out.modifiedZmp.y(), 0.0, 1e-12);
  // ZMP measured behind its reference: the target moves further ahead (k3 < 0).
  st.reset();
  zm = Vec3(-0.02, 0, 0);
  out = st.update(ref, zero, ref, ref, zero, &zm, s);
  EXPECT_NEAR(out.modifiedZmp.x(), c.k3 * 0.02, 1e-12);
  // The CoM-velocity filter: a step in velocity reaches 1 - exp(-2 pi 4 Hz t).
  st.reset();
  st.update(ref, zero, ref, ref, zero, &zm, s);
  for (int k = 0; k < 50; ++k) out = st.update(ref, zero, ref, ref, Vec3(0.1, 0, 0), nullptr, s);
  EXPECT_NEAR(out.filteredComVelocity.x(), 0.1 * (1 - std::exp(-2 * M_PI * 4.0 * 0.002 * 50)), 1e-12);
  // A huge error is bounded and then clamped into the support with the margin.
  st.reset();
  out = st.update(ref, zero, ref, Vec3(1.0, 0, 0), zero, &zm, s);
  EXPECT_TRUE(out.boundedCorrection);
  EXPECT_NEAR(out.modifiedZmp.x(), c.maxCorrection, 1e-12);
  SupportPolygon<8> small;
  small.addRectangle(SE3::Identity(), 0.2, 0.2);
  st.reset();
  out = st.update(ref, zero, ref, Vec3(1.0, 0, 0), zero, &zm, small);
  EXPECT_TRUE(out.clampedToSupport);
  EXPECT_NEAR(out.modifiedZmp.x(), 0.1 - c.supportMargin, 1e-12);
  // NaN in: a finite target out.
  st.reset();
  out = st.update(ref, zero, ref, Vec3(NAN, 0, 0), zero, &zm, s);
  EXPECT_TRUE(out.modifiedZmp.allFinite());
}

namespace {

/// An independent formulation of the default distribution problem (variables f_z, n_x, n_y per contact)
/// solved by enumerating active sets: the reference for the distributor.
struct BruteForce {
  MatX H, A, C;
  VecX g, b, d;
};

BruteForce formulate(const std::vector<DistributionContact>& cs, const Vec3& p) {
  const int n = 3 * static_cast<int>(cs.size());
  BruteForce bf;
  bf.H = MatX::Zero(n, n);
  bf.g = VecX::Zero(n);
  bf.A = MatX::Zero(3, n);
  bf.b = VecX::Zero(3);
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const auto& c = cs[k];
    const int o = 3 * static_cast<int>(k);
    const int comp[3] = {2, 3, 4};
    for (int i = 0; i < 3; ++i) {
      bf.H(o + i, o + i) = 2 * c.weight[comp[i]];
      bf.g[o + i] = -2 * c.weight[comp[i]] * c.reference[comp[i]];
    }
    // World wrench of the contact as a function of the local one.
    const Mat3& R = c.placement.R;
    const Vec3 r = c.placement.p - p;
    const Vec3 fFixed = R * Vec3(c.reference[0], c.reference[1], 0.0);
    const Vec3 nFixed = R * Vec3(0, 0, c.reference[5]);
    // total f_z: (R e_z)_z fz + fixed
    bf.A(0, o) = R(2, 2);
    bf.b[0] += (R * c.reference.head<3>()).z() - fFixed.z();
    // moments x, y about p: r x (R f) + R n
    for (int row = 0; row < 2; ++row) {
      bf.A(1 + row, o) = r.cross(R.col(2))[row];
      bf.A(1 + row, o + 1) = R(row, 0);
      bf.A(1 + row, o + 2) = R(row, 1);
      bf.b[1 + row] -= (r.cross(fFixed) + nFixed)[row];
    }
    const double mu = c.friction, hx = c.sizeX / 2, hy = c.sizeY / 2, fx = c.reference[0], fy = c.reference[1];
    const double nz = c.reference[5], mt = mu * std::min(hx, hy);
    auto add = [&](double afz, double anx, double any, double dd) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
      row[o] = afz;
      row[o + 1] = anx;
      row[o + 2] = any;
      rows.push_back(row);
      rhs.push_back(dd);
    };
    add(-1, 0, 0, -c.fzMin);
    add(1, 0, 0, c.fzMax);
    add(-mu, 0, 0, -std::abs(fx));  // mu fz >= |fx|
    add(-mu, 0, 0, -std::abs(fy));
    add(-hy, 1, 0, 0);
    add(-hy, -1, 0, 0);
    add(-hx, 0, 1, 0);
    add(-hx, 0, -1, 0);
    add(-mt, 0, 0, -std::abs(nz));
  }
  bf.C = MatX(rows.size(), n);
  bf.d = VecX(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    bf.C.row(i) = rows[i];
    bf.d[i] = rhs[i];
  }
  return bf;
}

/// Enumerates active sets of up to n - neq inequalities; returns the feasible KKT point of least cost.
bool bruteForce(const BruteForce& p, VecX& best) {
  const int n = static_cast<int>(p.H.rows()), neq = static_cast<int>(p.A.rows()), m = static_cast<int>(p.C.rows());
  double bestCost = INFINITY;
  std::vector<int> set;
  std::function<void(int)> rec = [&](int start) {
    const int q = static_cast<int>(set.size());
    MatX K = MatX::Zero(n + neq + q, n + neq + q);
    VecX r = VecX::Zero(n + neq + q);
    K.topLeftCorner(n, n) = p.H;
    r.head(n) = -p.g;
    K.block(n, 0, neq, n) = p.A;
    K.block(0, n, n, neq) = p.A.transpose();
    r.segment(n, neq) = p.b;
    for (int i = 0; i < q; ++i) {
      K.block(n + neq + i, 0, 1, n) = p.C.row(set[i]);
      K.block(0, n + neq + i, n, 1) = p.C.row(set[i]).transpose();
      r[n + neq + i] = p.d[set[i]];
    }
    Eigen::FullPivLU<MatX> lu(K);
    if (lu.rank() == K.rows()) {
      const VecX s = lu.solve(r);
      const VecX x = s.head(n);
      bool ok = (p.C * x - p.d).maxCoeff() <= 1e-7;
      for (int i = 0; i < q; ++i) ok = ok && s[n + neq + i] >= -1e-9;  // lambda >= 0: H x + g + A^T nu + C^T lambda = 0
      const double cost = 0.5 * x.dot(p.H * x) + p.g.dot(x);
      if (ok && cost < bestCost) { bestCost = cost; best = x; }
    }
    if (q == n - neq) return;
    for (int i = start; i < m; ++i) {
      set.push_back(i);
      rec(i + 1);
      set.pop_back();
    }
  };
  rec(0);
  return std::isfinite(bestCost);
}

}  // namespace

/// A KKT certificate of optimality for the brute-force QP min 1/2 x'Hx + g'x, A x = b, C x <= d at x: the
/// rows within 1e-7 of their bound taken as active, multipliers for them and the equalities from the
/// stationarity H x + g + A' mu + C_I' lambda = 0 (least squares; unique for independent active rows). The
/// certificate holds when that residual is small and every lambda >= 0, relative to the gradient's scale.
struct KktCertificate {
  int active = 0;
  double residual = 0, minLambda = 0;  // both relative to the scale of H x and g
  bool holds() const { return residual < 1e-6 && minLambda > -1e-6; }
};

KktCertificate kktCertificate(const BruteForce& bf, const VecX& x) {
  const VecX slack = bf.C * x - bf.d;
  std::vector<int> act;
  for (int i = 0; i < slack.size(); ++i)
    if (slack[i] > -1e-7 * (1.0 + std::abs(bf.d[i]))) act.push_back(i);
  const int ne = static_cast<int>(bf.A.rows()), na = static_cast<int>(act.size());
  MatX J(x.size(), ne + na);
  J.leftCols(ne) = bf.A.transpose();
  for (int k = 0; k < na; ++k) J.col(ne + k) = bf.C.row(act[k]).transpose();
  const VecX grad = bf.H * x + bf.g;
  const VecX mult = Eigen::CompleteOrthogonalDecomposition<MatX>(J).solve(-grad);
  const double scale = 1.0 + (bf.H * x).cwiseAbs().maxCoeff() + bf.g.cwiseAbs().maxCoeff();
  KktCertificate c;
  c.active = na;
  c.residual = (grad + J * mult).cwiseAbs().maxCoeff() / scale;
  c.minLambda = na ? mult.tail(na).minCoeff() / scale : 0.0;
  return c;
}

TEST(WrenchDistribution, MatchesBruteForceAndKeepsEveryConstraint) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  WrenchDistributor dist(4);
  int optimal = 0, checked = 0, fourOptimal = 0, perturbations = 0, fourActive = 0, notCertified = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Brute force (about 1000 active sets) on two contacts; four contacts are checked for feasibility, by a
    // KKT certificate, and against random feasible perturbations (none may lower the cost).
    const int count = trial % 2 ? 2 : 4;
    std::vector<DistributionContact> cs(count);
    double ftot = 0;
    for (auto& c : cs) {
      const Vec3 tilt(0.1 * U(rng), 0.1 * U(rng), 0.3 * U(rng));
      c.placement = SE3(Eigen::AngleAxisd(tilt.norm(), tilt.normalized()).toRotationMatrix(),
                        Vec3(0.4 * U(rng), 0.4 * U(rng), 0.6 + 0.05 * U(rng)));
      c.sizeX = 0.1 + 0.1 * (U(rng) + 1);
      c.sizeY = 0.05 + 0.05 * (U(rng) + 1);
      c.friction = 0.5 + 0.2 * U(rng);
      c.fzMin = 5.0;
      c.fzMax = 1000.0;
      c.reference << 5 * U(rng), 5 * U(rng), 200 + 150 * U(rng), 2 * U(rng), 2 * U(rng), 0.5 * U(rng);
      ftot += c.reference[2];
    }
    // A target ZMP near the middle of the contacts (sometimes outside what they can realize).
    Vec3 p = Vec3::Zero();
    for (const auto& c : cs) p += c.placement.p * c.reference[2] / ftot;
    p.head<2>() += Vec3(0.15 * U(rng), 0.15 * U(rng), 0).head<2>();
    std::vector<Vec6> out(count);
    const DistributionStatus st = dist.solve(cs.data(), count, p, out.data());
    const BruteForce bf = formulate(cs, p);
    VecX x(3 * count);
    for (int k = 0; k < count; ++k) x.segment<3>(3 * k) = out[k].segment<3>(2);
    if (count == 2) {
      VecX ref;
      const bool feasible = bruteForce(bf, ref);
      if (!feasible) {
        EXPECT_NE(st, DistributionStatus::Optimal) << trial;
        continue;
      }
      ASSERT_EQ(st, DistributionStatus::Optimal) << trial;
      EXPECT_LT((x - ref).norm(), 1e-6 * (1 + ref.norm())) << trial;
    } else {
      if (st != DistributionStatus::Optimal) continue;
      ++fourOptimal;
      const KktCertificate kkt = kktCertificate(bf, x);
      EXPECT_TRUE(kkt.holds()) << trial << ": residual " << kkt.residual << ", min lambda " << kkt.minLambda;
      fourActive += kkt.active;
      bool controlled = false;  // the certificate's negative control: a feasible point near x is not optimal
      // Perturb within the equality constraints' null space; feasible perturbations must not do better.
      const MatX N = Eigen::FullPivLU<MatX>(bf.A).kernel();
      const double cost = 0.5 * x.dot(bf.H * x) + bf.g.dot(x);
      for (int i = 0; i < 200; ++i) {
        VecX dz(N.cols());
        for (int j = 0; j < dz.size(); ++j) dz[j] = U(rng);
        // The control's point a full step away (a random fraction of it could lie inside the certificate's
        // tolerance); the others anywhere up to it.
        const double step = controlled ? std::abs(U(rng)) : 1.0;
        const VecX y = x + 1e-3 * (1 + x.norm()) * (N * dz).normalized() * step;
        if ((bf.C * y - bf.d).maxCoeff() > 0) continue;
        ++perturbations;
        if (!controlled) {
          EXPECT_FALSE(kktCertificate(bf, y).holds()) << trial << ": a moved point certified optimal";
          controlled = true;
          ++notCertified;
        }
        EXPECT_GE(0.5 * y.dot(bf.H * y) + bf.g.dot(y), cost - 1e-9 * (1 + std::abs(cost))) << trial;
      }
    }
    ++optimal;
    EXPECT_LT((bf.A * x - bf.b).cwiseAbs().maxCoeff(), 1e-7) << trial;
    EXPECT_LT((bf.C * x - bf.d).maxCoeff(), 1e-7) << trial;
    // Unselected components stay at their references.
    for (int k = 0; k < count; ++k) {
      EXPECT_EQ(out[k][0], cs[k].reference[0]);
      EXPECT_EQ(out[k][5], cs[k].reference[5]);
    }
    ++checked;
  }
  EXPECT_GT(optimal, 100);
  // The four-contact half must be exercised on its own (a distributor failing every 4-contact solve would
  // otherwise pass on the 2-contact half), with constraints active and perturbations actually tried.
  EXPECT_GT(fourOptimal, 150);  // 186 of the 200 today
  EXPECT_GT(fourActive, fourOptimal) << "active rows over the 4-contact optima";
  EXPECT_GT(perturbations, 50 * fourOptimal) << "feasible perturbations tried";
  EXPECT_GT(notCertified, fourOptimal / 2) << "moved points the certificate was shown to reject";
  std::printf("4 contacts: %d optimal, %d active rows, %d feasible perturbations\n", fourOptimal, fourActive,
              perturbations);
  RecordProperty("brute_force_checked", std::to_string(checked));
}

TEST(WrenchDistribution, InfeasibleTargetsRelaxTheMomentAndKeepTheLimits) {
  WrenchDistributor dist(2);
  std::vector<DistributionContact> cs(2);
  cs[0].placement = SE3(Mat3::Identity(), Vec3(0, 0.2, 0.6));
  cs[1].placement = SE3(Mat3::Identity(), Vec3(0, -0.2, 0.6));
  for (auto& c : cs) { c.reference << 0, 0, 300, 0, 0, 0; c.sizeX = 0.2; c.sizeY = 0.1; c.fzMin = 10; }
  std::vector<Vec6> out(2);
  // The middle: symmetric split.
  ASSERT_EQ(dist.solve(cs.data(), 2, Vec3(0, 0, 0.6), out.data()), DistributionStatus::Optimal);
  EXPECT_NEAR(out[0][2], 300, 1e-6);
  EXPECT_NEAR(out[1][2], 300, 1e-6);
  // Far outside: relaxed, still within the per-contact limits and keeping the total force.
  ASSERT_EQ(dist.solve(cs.data(), 2, Vec3(0, 1.0, 0.6), out.data()), DistributionStatus::MomentRelaxed);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GE(out[k][2], 10 - 1e-9);
    EXPECT_LE(std::abs(out[k][3]), 0.05 * out[k][2] + 1e-9);
  }
  EXPECT_LT(out[1][2], out[0][2]);  // shifted towards the target side as far as allowed
  EXPECT_NEAR(out[0][2] + out[1][2], 600, 1e-6);  // the moment gives, the total force does not
  // A contact that is breaking (f_max ramps to 0) sheds its load to the other.
  cs[1].fzMin = 0;
  cs[1].fzMax = 20;
  ASSERT_NE(dist.solve(cs.data(), 2, Vec3(0, 0, 0.6), out.data()), DistributionStatus::InvalidInput);
  EXPECT_EQ(dist.status(), DistributionStatus::MomentRelaxed);
  EXPECT_LE(out[1][2], 20 + 1e-9);
  EXPECT_NEAR(out[0][2] + out[1][2], 600, 1e-6);  // the other takes the rest, whatever the ZMP
  // Both at a 200 N ceiling under a 600 N plan: the force itself gives way, each contact at its limit.
  cs[0].fzMax = cs[1].fzMax = 200;
  cs[1].fzMin = 10;
  ASSERT_EQ(dist.solve(cs.data(), 2, Vec3(0, 0, 0.6), out.data()), DistributionStatus::ForceRelaxed);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(out[k][2], 200, 1e-6) << k;
  EXPECT_STREQ(toString(DistributionStatus::ForceRelaxed), "force-relaxed");
  // Bad input is refused.
  cs[0].reference[2] = NAN;
  EXPECT_EQ(dist.solve(cs.data(), 2, Vec3(0, 0, 0.6), out.data()), DistributionStatus::InvalidInput);
}

// No QP solution at all (a breaking contact planned with more tangential force than friction allows at its
// f_max): the fallback sends the planned wrenches clipped to each contact's limits. Every limit is checked
// on every component, and clipped means clipped: a component inside its bound keeps its planned value, one
// outside lands on the bound.
TEST(WrenchDistribution, TheFallbackClipsEveryComponentIntoItsContactsLimits) {
  WrenchDistributor dist(4);
  std::vector<DistributionContact> cs(4);
  for (int k = 0; k < 4; ++k) {
    cs[k].placement = SE3(Eigen::AngleAxisd(0.1 * k, Vec3::UnitZ()).toRotationMatrix(), Vec3(0.3 * (k % 2), 0.2 * k - 0.3, 0.6));
    cs[k].sizeX = 0.2 + 0.05 * k;
    cs[k].sizeY = 0.1 + 0.02 * k;
    cs[k].friction = 0.5 + 0.1 * k;
    cs[k].fzMin = 5.0;
  }
  cs[0].fzMin = 0.0;  // breaking: every component beyond what 20 N allows
  cs[0].fzMax = 20.0;
  cs[0].reference << 30, -40, 100, 5, -6, 3;
  cs[1].fzMin = 50.0;  // below f_min: raised, then n_x clipped at the raised f_z and the rest kept
  cs[1].reference << -20, 10, 10, -4, 1, 0.5;
  cs[2].reference << 10, -5, 300, 2, -3, 1;  // inside every limit: kept as planned
  cs[3].fzMin = 30.0;  // f_min above f_max: f_max wins
  cs[3].fzMax = 10.0;
  cs[3].reference << 0, 0, 20, 0, 0, 0;
  std::vector<Vec6> out(4);
  ASSERT_EQ(dist.solve(cs.data(), 4, Vec3(0.1, 0, 0.6), out.data()), DistributionStatus::Fallback);
  for (int k = 0; k < 4; ++k) {
    const DistributionContact& c = cs[k];
    const Vec6& w = out[k];
    const double fz = w[2], lo = std::min(c.fzMin, c.fzMax), mu = c.friction, hx = c.sizeX / 2, hy = c.sizeY / 2;
    EXPECT_GE(fz, lo) << k;
    EXPECT_LE(fz, c.fzMax) << k;
    EXPECT_EQ(fz, std::clamp(c.reference[2], lo, c.fzMax)) << k;
    const double bound[6] = {mu * fz, mu * fz, fz, hy * fz, hx * fz, mu * std::min(hx, hy) * fz};
    const char* what[6] = {"friction x", "friction y", "", "CoP y (n_x)", "CoP x (n_y)", "torsion"};
    for (int i : {0, 1, 3, 4, 5}) {
      EXPECT_LE(std::abs(w[i]), bound[i] * (1 + 1e-12)) << "contact " << k << ": " << what[i];
      const double r = c.reference[i];
      if (std::abs(r) <= bound[i]) EXPECT_EQ(w[i], r) << "contact " << k << ": " << what[i] << " changed inside its bound";
      else EXPECT_NEAR(w[i], std::copysign(bound[i], r), 1e-12 * bound[i]) << "contact " << k << ": " << what[i];
    }
  }
  EXPECT_EQ(out[0][2], 20.0);
  EXPECT_EQ(out[1][2], 50.0);
  EXPECT_EQ(out[3][2], 10.0);
  EXPECT_EQ(out[2], cs[2].reference);
  // The clip did touch the components the test means to check.
  EXPECT_NE(out[0].head<2>(), cs[0].reference.head<2>());
  EXPECT_NE(out[0].tail<3>(), cs[0].reference.tail<3>());
  EXPECT_NE(out[1][3], cs[1].reference[3]);
  // A solvable problem afterwards is solved again.
  cs[0].reference << 0, 0, 10, 0, 0, 0;
  cs[3].fzMin = 0.0;
  cs[3].reference[2] = 5.0;
  EXPECT_NE(dist.solve(cs.data(), 4, Vec3(0.1, 0, 0.6), out.data()), DistributionStatus::Fallback);
}

TEST(DampingControl, YieldsToAForceErrorAndReturnsWhenItIsGone) {
  DampingControlConfig c;
  DampingControl dc(c);
  // A constant 30 N error: the steady displacement is e / K, reached with time constant D / K.
  for (int k = 0; k < 5000; ++k) dc.update(Vec3(0, 0, 30), Vec3::Zero());
  EXPECT_NEAR(dc.displacement().z(), 30.0 / c.stiffness.z(), 1e-6);
  // Early on it moves at e / D.
  DampingControl fresh(c);
  fresh.update(Vec3(0, 0, 30), Vec3::Zero());
  EXPECT_NEAR(fresh.displacement().z(), c.dt * 30 / (c.damping.z() + c.dt * c.stiffness.z()), 1e-15);
  // Back to the plan when the error goes, and bounded meanwhile.
  for (int k = 0; k < 20000; ++k) dc.update(Vec3::Zero(), Vec3::Zero());
  EXPECT_LT(dc.displacement().norm(), 1e-6);
  for (int k = 0; k < 5000; ++k) dc.update(Vec3(1e5, 0, 0), Vec3::Zero());
  EXPECT_TRUE(dc.limited());
  EXPECT_NEAR(dc.displacement().norm(), c.maxDisplacement, 1e-12);
  const Vec3 before = dc.displacement();
  dc.update(Vec3(NAN, 0, 0), Vec3::Zero());
  EXPECT_EQ(dc.displacement(), before);
}

TEST(AttitudeEstimator, IntegratesTheGyroAndConvergesToTheTiltOfGravity) {
  // Start 0.2 rad off in roll, at rest: the tilt converges to the accelerometer's with time constant 1/k.
  AttitudeEstimator est(1.0);
  const Mat3 truth = Eigen::AngleAxisd(0.1, Vec3::UnitY()).toRotationMatrix();
  est.reset(Eigen::AngleAxisd(0.2, Vec3::UnitX()).toRotationMatrix() * truth);
  const Vec3 f = truth.transpose() * Vec3(0, 0, 9.80665);  // specific force at rest, root = IMU frame
  auto tiltError = [&] { return std::acos(std::min(1.0, (est.rotation().transpose() * Vec3::UnitZ()).dot(f.normalized()))); };
  EXPECT_NEAR(tiltError(), 0.2, 1e-12);
  for (int k = 0; k < 500; ++k) est.update(Vec3::Zero(), f, Mat3::Identity(), 0.002);  // 1 s: one time constant
  EXPECT_NEAR(tiltError(), 0.2 * std::exp(-1.0), 0.02 * 0.2 * std::exp(-1.0));
  for (int k = 0; k < 4500; ++k) est.update(Vec3::Zero(), f, Mat3::Identity(), 0.002);  // 10 s in all
  EXPECT_LT(tiltError(), 0.2 * std::exp(-9.0));
  // Pure rotation, gravity gate closed (an impact-like accelerometer): the gyro alone is integrated exactly.
  AttitudeEstimator gyro(1.0);
  gyro.reset(Mat3::Identity());
  for (int k = 0; k < 500; ++k) gyro.update(Vec3(0, 0, 0.5), Vec3(0, 0, 30.0), Mat3::Identity(), 0.002);  // 1 s
  EXPECT_LT((gyro.rotation() - Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix()).norm(), 1e-9);
  // Yaw replaced, tilt kept.
  const Mat3 e = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix() * Eigen::AngleAxisd(0.1, Vec3::UnitX()).toRotationMatrix();
  const Mat3 r = AttitudeEstimator::withYawOf(e, Mat3::Identity());
  EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), 0.0, 1e-12);
  EXPECT_NEAR((r.transpose() * Vec3::UnitZ() - e.transpose() * Vec3::UnitZ()).norm(), 0.0, 1e-12);
}

// --- inverse kinematics ---------------------------------------------------------------------------------

TEST(InverseKinematics, PlacesAHandAtAReachableTargetMovingOnlyItsArm) {
  const Model& m = test::dmcJaxon();
  Data d(m);
  std::mt19937_64 rng(21);
  const Index palm = m.frameId("rarm_palm");
  const std::vector<Index> dofs = chainDofs(m, palm, m.bodyId("CHEST_LINK2"));
  ASSERT_EQ(dofs.size(), 8u);  // RARM_JOINT0 .. 7
  int converged = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // A target that exists: the hand placement of another arm configuration.
    VecX q = neutral(m);
    VecX qt = q;
    for (Index v : dofs) {
      const Index b = [&] { for (Index k = 1; k < m.nbodies; ++k) if (m.idxV[k] == v) return k; return Index(-1); }();
      const double lo = std::max(-1.2, m.lowerPositionLimit[m.idxQ[b]]), hi = std::min(1.2, m.upperPositionLimit[m.idxQ[b]]);
      qt[m.idxQ[b]] = std::uniform_real_distribution<double>(lo, hi)(rng) * 0.6;
    }
    forwardKinematics(m, d, qt);
    updateFramePlacements(m, d);
    IkTask task;
    task.frame = palm;
    task.target = d.oMf[palm];
    const VecX before = q;
    IkWorkspace ws(m, 1, dofs.size());
    const IkResult r = inverseKinematics(m, d, ws, q, {task}, dofs, 200, 1e-8);
    forwardKinematics(m, d, q);
    updateFramePlacements(m, d);
    if (r.converged) {
      ++converged;
      EXPECT_LT((d.oMf[palm].p - task.target.p).norm(), 1e-7);
      EXPECT_LT(log3(d.oMf[palm].R.transpose() * task.target.R).norm(), 1e-6);
    }
    // Everything outside the chain is untouched.
    VecX moved = difference(m, before, q);
    for (Index v : dofs) moved[v] = 0.0;
    EXPECT_EQ(moved.cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_GE(converged, 18);  // damped least squares from the neutral posture: nearly always
}

TEST(InverseKinematics, AnUnreachableTargetStopsAtTheClosestPointWithoutBlowingUp) {
  const Model& m = test::dmcJaxon();
  Data d(m);
  VecX q = neutral(m);
  const Index palm = m.frameId("larm_palm");
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  IkTask task;
  task.frame = palm;
  task.target = d.oMf[palm];
  task.target.p += Vec3(0, 2.0, 0);  // two metres to the left: out of reach
  IkWorkspace ws;  // sized by the call
  const IkResult r = inverseKinematics(m, d, ws, q, {task}, chainDofs(m, palm, m.bodyId("CHEST_LINK2")), 300);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(q.allFinite());
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  EXPECT_GT(d.oMf[palm].p.y(), task.target.p.y() - 2.0 + 0.3);  // it reached out towards the target
}
