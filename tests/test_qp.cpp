// The Goldfarb–Idnani QP solver against independent references: KKT conditions on random problems, brute-force
// active-set enumeration, closed forms, Farkas-certified infeasible sets, and the failure statuses.
#include <dmc/qp.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace dmc;

namespace {

struct Problem {
  MatX H;
  VecX g;
  MatX Aeq;
  VecX beq;
  MatX Cin;
  VecX din;
  int n() const { return static_cast<int>(H.rows()); }
};

double normal(std::mt19937& rng, double s = 1.0) { return std::normal_distribution<double>(0.0, s)(rng); }
double uniform(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
int uniformInt(std::mt19937& rng, int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
MatX randomMatrix(int r, int c, std::mt19937& rng) {
  MatX M(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) M(i, j) = normal(rng);
  return M;
}
VecX randomVector(int n, std::mt19937& rng, double s = 1.0) {
  VecX v(n);
  for (int i = 0; i < n; ++i) v[i] = normal(rng, s);
  return v;
}
MatX randomSpd(int n, std::mt19937& rng) {
  const MatX B = randomMatrix(n, n, rng);
  MatX H = B.transpose() * B + uniform(rng, 0.05, 1.0) * MatX::Identity(n, n);
  return 0.5 * (H + H.transpose());
}

// Feasible by construction: x0 satisfies everything, about a third of the inequalities with zero slack.
Problem randomFeasible(int n, int neq, int nin, std::mt19937& rng) {
  Problem p;
  const double scale = std::pow(10.0, uniform(rng, -2.0, 2.0));  // units of the cost
  p.H = scale * randomSpd(n, rng);
  p.g = scale * randomVector(n, rng, 3.0);
  p.Aeq = randomMatrix(neq, n, rng);
  const VecX x0 = randomVector(n, rng);
  p.beq = p.Aeq * x0;
  p.Cin = randomMatrix(nin, n, rng);
  p.din = p.Cin * x0;
  for (int i = 0; i < nin; ++i)
    if (uniformInt(rng, 0, 2) != 0) p.din[i] += std::exponential_distribution<double>(1.0)(rng);
  return p;
}

double objective(const Problem& p, const VecX& x) { return 0.5 * x.dot(p.H * x) + p.g.dot(x); }

// KKT conditions at (x, mu, lambda), each residual relative to the magnitude of the terms it sums.
void expectKkt(const Problem& p, const QpSolver& s, const VecX& x, double tol, const char* what) {
  const VecX mu = s.equalityMultipliers(), lam = s.inequalityMultipliers();
  ASSERT_EQ(mu.size(), p.Aeq.rows()) << what;
  ASSERT_EQ(lam.size(), p.Cin.rows()) << what;
  const MatX Aeq = p.Aeq.rows() ? p.Aeq : MatX::Zero(0, p.n());
  const MatX Cin = p.Cin.rows() ? p.Cin : MatX::Zero(0, p.n());
  const VecX stat = p.H * x + p.g + Aeq.transpose() * mu + Cin.transpose() * lam;
  const VecX statScale = p.H.cwiseAbs() * x.cwiseAbs() + p.g.cwiseAbs() + Aeq.transpose().cwiseAbs() * mu.cwiseAbs() +
                         Cin.transpose().cwiseAbs() * lam.cwiseAbs();
  for (int i = 0; i < p.n(); ++i)
    EXPECT_LE(std::abs(stat[i]), tol * std::max(1.0, statScale[i])) << what << " stationarity " << i;
  double worst = 0.0;
  for (int i = 0; i < Aeq.rows(); ++i) {
    const double r = Aeq.row(i).dot(x) - p.beq[i];
    worst = std::max(worst, std::abs(r));
    EXPECT_LE(std::abs(r), tol * std::max(1.0, Aeq.row(i).cwiseAbs().dot(x.cwiseAbs()) + std::abs(p.beq[i])))
        << what << " equality " << i;
  }
  std::vector<bool> listed(Cin.rows(), false);
  for (int k = 0; k < s.activeSet().size(); ++k) listed[s.activeSet()[k]] = true;
  for (int i = 0; i < Cin.rows(); ++i) {
    const double r = Cin.row(i).dot(x) - p.din[i];
    const double rowScale = std::max(1.0, Cin.row(i).cwiseAbs().dot(x.cwiseAbs()) + std::abs(p.din[i]));
    worst = std::max(worst, r);
    EXPECT_LE(r, tol * rowScale) << what << " inequality " << i;
    EXPECT_GE(lam[i], 0.0) << what << " dual feasibility " << i;
    EXPECT_LE(std::abs(lam[i] * r), tol * std::max(1.0, lam[i]) * rowScale) << what << " complementarity " << i;
    if (!listed[i]) {
      EXPECT_EQ(lam[i], 0.0) << what << " inactive with a multiplier " << i;
    } else {
      EXPECT_LE(std::abs(r), tol * rowScale) << what << " listed active but slack " << i;
    }
  }
  EXPECT_NEAR(s.maxViolation(), worst, 1e-12 * (1.0 + std::abs(worst))) << what;
  EXPECT_NEAR(s.objective(), objective(p, x), 1e-9 * std::max(1.0, std::abs(objective(p, x)))) << what;
}

QpStatus solve(QpSolver& s, const Problem& p, VecX& x) { return s.solve(p.H, p.g, p.Aeq, p.beq, p.Cin, p.din, x); }

// Brute force: every active set S (with all equalities), KKT system by full-pivot LU, the feasible
// candidate of lowest cost.
bool bruteForce(const Problem& p, VecX& best, double& bestCost) {
  const int n = p.n(), neq = static_cast<int>(p.Aeq.rows()), nin = static_cast<int>(p.Cin.rows());
  bool found = false;
  bestCost = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << nin); ++mask) {
    std::vector<int> S;
    for (int i = 0; i < nin; ++i)
      if (mask & (1 << i)) S.push_back(i);
    const int m = neq + static_cast<int>(S.size());
    if (m > n) continue;
    MatX K = MatX::Zero(n + m, n + m);
    VecX rhs = VecX::Zero(n + m);
    K.topLeftCorner(n, n) = p.H;
    rhs.head(n) = -p.g;
    for (int i = 0; i < m; ++i) {
      const VecX a = i < neq ? VecX(p.Aeq.row(i).transpose()) : VecX(p.Cin.row(S[i - neq]).transpose());
      K.block(n + i, 0, 1, n) = a.transpose();
      K.block(0, n + i, n, 1) = a;
      rhs[n + i] = i < neq ? p.beq[i] : p.din[S[i - neq]];
    }
    Eigen::FullPivLU<MatX> lu(K);
    if (!lu.isInvertible()) continue;
    const VecX sol = lu.solve(rhs);
    const VecX x = sol.head(n);
    bool feasible = true;
    for (int i = 0; i < nin; ++i)
      if (p.Cin.row(i).dot(x) - p.din[i] >
          1e-9 * (1.0 + std::abs(p.din[i]) + p.Cin.row(i).cwiseAbs().dot(x.cwiseAbs())))
        feasible = false;
    if (!feasible) continue;
    const double c = objective(p, x);
    if (c < bestCost) {
      bestCost = c;
      best = x;
      found = true;
    }
  }
  return found;
}

}  // namespace

// 1. KKT on 1200 random feasible problems of sizes 1..20, one solver reused across all sizes.
TEST(Qp, RandomFeasibleKkt) {
  std::mt19937 rng(20240601);
  QpSolver s(20, 10, 60);
  int trials = 0, withActive = 0, maxIter = 0;
  for (int t = 0; t < 1200; ++t) {
    const int n = uniformInt(rng, 1, 20), neq = uniformInt(rng, 0, n / 2), nin = uniformInt(rng, 0, 3 * n);
    const Problem p = randomFeasible(n, neq, nin, rng);
    VecX x = VecX::Zero(n);
    const QpStatus st = solve(s, p, x);
    ASSERT_EQ(st, QpStatus::Optimal) << "trial " << t << " n " << n << " neq " << neq << " nin " << nin;
    expectKkt(p, s, x, 1e-8, "random");
    ++trials;
    if (s.activeSet().size() > 0) ++withActive;
    maxIter = std::max(maxIter, s.iterations());
    if (HasFailure()) {
      ADD_FAILURE() << "trial " << t << " n " << n << " neq " << neq << " nin " << nin;
      return;
    }
  }
  EXPECT_EQ(trials, 1200);
  EXPECT_GT(withActive, 900);  // the problems really exercise the inequalities
  RecordProperty("max_iterations", maxIter);
}

// Badly scaled H = D H0 D with D spanning 1e-3..1e3 (cond(H) up to ~1e13): still Optimal, KKT to 1e-7. On this
// platform's <random>, one of these problems (index 6535) ends at a degenerate vertex where a tight row is
// dependent on the active set and violated only by round-off, the case the solver must skip rather than call
// Infeasible.
TEST(Qp, IllConditionedHessianKkt) {
  std::mt19937 rng(12347);
  QpSolver s(20, 10, 60);
  for (int t = 0; t < 7000; ++t) {
    const int n = uniformInt(rng, 1, 20), neq = uniformInt(rng, 0, n / 2), nin = uniformInt(rng, 0, 3 * n);
    MatX B(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) B(i, j) = normal(rng);
    const double reg = uniform(rng, 0.05, 1.0);
    Problem p;
    p.H = B.transpose() * B + reg * MatX::Identity(n, n);
    p.H = 0.5 * (p.H + p.H.transpose());
    VecX D(n);
    for (int i = 0; i < n; ++i) D[i] = std::pow(10.0, uniform(rng, -3.0, 3.0));
    p.H = D.asDiagonal() * p.H * D.asDiagonal();
    p.H = 0.5 * (p.H + p.H.transpose());
    p.g.resize(n);
    for (int i = 0; i < n; ++i) p.g[i] = 3.0 * normal(rng);
    p.Aeq.resize(neq, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < neq; ++i) p.Aeq(i, j) = normal(rng);
    VecX x0(n);
    for (int i = 0; i < n; ++i) x0[i] = normal(rng);
    p.beq = p.Aeq * x0;
    p.Cin.resize(nin, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < nin; ++i) p.Cin(i, j) = normal(rng);
    p.din = p.Cin * x0;
    for (int i = 0; i < nin; ++i)
      if (uniformInt(rng, 0, 2)) p.din[i] += std::exponential_distribution<double>(1.0)(rng);
    VecX x(n);
    ASSERT_EQ(solve(s, p, x), QpStatus::Optimal) << "trial " << t;
    expectKkt(p, s, x, 1e-7, "ill-conditioned");
    if (HasFailure()) {
      ADD_FAILURE() << "trial " << t;
      return;
    }
  }
}

// 2. Brute-force active-set enumeration on small problems.
TEST(Qp, BruteForceSmall) {
  std::mt19937 rng(7);
  QpSolver s(4, 4, 6);
  int compared = 0;
  for (int t = 0; t < 600; ++t) {
    const int n = uniformInt(rng, 1, 4), neq = uniformInt(rng, 0, std::min(2, n)), nin = uniformInt(rng, 0, 6);
    const Problem p = randomFeasible(n, neq, nin, rng);
    VecX ref;
    double refCost = 0.0;
    ASSERT_TRUE(bruteForce(p, ref, refCost)) << "trial " << t;
    VecX x = VecX::Zero(n);
    ASSERT_EQ(solve(s, p, x), QpStatus::Optimal) << "trial " << t;
    const double sx = std::max(1.0, ref.lpNorm<Eigen::Infinity>());
    EXPECT_LE((x - ref).lpNorm<Eigen::Infinity>(), 1e-7 * sx) << "trial " << t;
    EXPECT_NEAR(objective(p, x), refCost, 1e-9 * std::max(1.0, std::abs(refCost))) << "trial " << t;
    EXPECT_NEAR(s.objective(), refCost, 1e-9 * std::max(1.0, std::abs(refCost))) << "trial " << t;
    ++compared;
  }
  EXPECT_EQ(compared, 600);
}

// 3. Closed forms.
TEST(Qp, Unconstrained) {
  std::mt19937 rng(3);
  QpSolver s(8, 0, 0);
  for (int n = 1; n <= 8; ++n) {
    const MatX H = randomSpd(n, rng);
    const VecX g = randomVector(n, rng);
    VecX x(n);
    ASSERT_EQ(s.solve(H, g, MatX(0, n), VecX(0), MatX(0, 0), VecX(0), x), QpStatus::Optimal);
    const VecX ref = H.llt().solve(-g);
    EXPECT_LE((x - ref).lpNorm<Eigen::Infinity>(), 1e-10 * std::max(1.0, ref.lpNorm<Eigen::Infinity>()));
    EXPECT_EQ(s.iterations(), 0);
    EXPECT_EQ(s.activeSet().size(), 0);
    EXPECT_EQ(s.maxViolation(), 0.0);
  }
}

TEST(Qp, BoxWithDiagonalHessianIsAClamp) {
  std::mt19937 rng(4);
  QpSolver s(10, 0, 20);
  for (int t = 0; t < 50; ++t) {
    const int n = uniformInt(rng, 1, 10);
    VecX h(n), g(n), lb(n), ub(n);
    for (int i = 0; i < n; ++i) {
      h[i] = uniform(rng, 0.1, 10.0);
      g[i] = normal(rng, 3.0);
      lb[i] = uniform(rng, -2.0, 0.0);
      ub[i] = uniform(rng, 0.0, 2.0);
    }
    Problem p;
    p.H = h.asDiagonal();
    p.g = g;
    p.Aeq.resize(0, n);
    p.beq.resize(0);
    p.Cin.resize(2 * n, n);
    p.Cin << MatX::Identity(n, n), -MatX::Identity(n, n);
    p.din.resize(2 * n);
    p.din << ub, -lb;
    VecX x(n);
    ASSERT_EQ(solve(s, p, x), QpStatus::Optimal);
    for (int i = 0; i < n; ++i) {
      const double free = -g[i] / h[i], ref = std::clamp(free, lb[i], ub[i]);
      EXPECT_NEAR(x[i], ref, 1e-12 * (1.0 + std::abs(ref)));
      // λ_upper = -(h x + g) when the upper bound binds, λ_lower = h x + g when the lower one does.
      const double grad = h[i] * ref + g[i];
      EXPECT_NEAR(s.inequalityMultipliers()[i], free > ub[i] ? -grad : 0.0, 1e-10 * (1.0 + std::abs(grad)));
      EXPECT_NEAR(s.inequalityMultipliers()[n + i], free < lb[i] ? grad : 0.0, 1e-10 * (1.0 + std::abs(grad)));
    }
    expectKkt(p, s, x, 1e-10, "box");
  }
}

TEST(Qp, SingleEquality) {
  std::mt19937 rng(5);
  QpSolver s(6, 1, 0);
  for (int n = 1; n <= 6; ++n) {
    const MatX H = randomSpd(n, rng);
    const VecX g = randomVector(n, rng), a = randomVector(n, rng);
    const double b = normal(rng);
    // x = -H⁻¹ (g + a μ), aᵀ x = b  ⇒  μ = -(b + aᵀ H⁻¹ g) / (aᵀ H⁻¹ a).
    const Eigen::LLT<MatX> llt(H);
    const VecX Hig = llt.solve(g), Hia = llt.solve(a);
    const double mu = -(b + a.dot(Hig)) / a.dot(Hia);
    const VecX ref = -(Hig + mu * Hia);
    VecX x(n);
    ASSERT_EQ(s.solve(H, g, a.transpose(), VecX::Constant(1, b), MatX(0, n), VecX(0), x), QpStatus::Optimal);
    EXPECT_LE((x - ref).lpNorm<Eigen::Infinity>(), 1e-10 * std::max(1.0, ref.lpNorm<Eigen::Infinity>()));
    EXPECT_NEAR(s.equalityMultipliers()[0], mu, 1e-10 * std::max(1.0, std::abs(mu)));
    EXPECT_NEAR(a.dot(x), b, 1e-12 * (1.0 + std::abs(b)));
  }
}

// 4. Infeasibility.
TEST(Qp, ContradictoryBoundsAreInfeasible) {
  QpSolver s(3, 0, 2);
  for (int n = 1; n <= 3; ++n) {
    const MatX H = MatX::Identity(n, n);
    MatX Cin = MatX::Zero(2, n);
    Cin(0, 0) = 1.0;   //  x0 ≤ -1
    Cin(1, 0) = -1.0;  // -x0 ≤ -1, i.e. x0 ≥ 1
    const VecX din = VecX::Constant(2, -1.0);
    VecX x = VecX::Constant(n, 42.0);
    EXPECT_EQ(s.solve(H, VecX::Zero(n), MatX(0, n), VecX(0), Cin, din, x), QpStatus::Infeasible);
    EXPECT_TRUE((x.array() == 42.0).all());
    EXPECT_EQ(s.activeSet().size(), 0);
    EXPECT_EQ(s.inequalityMultipliers().size(), 0);
    EXPECT_TRUE(std::isinf(s.maxViolation()));
  }
}

// Random infeasible sets with a Farkas certificate y ≥ 0 (and μ free for equality rows):
// Aeqᵀ μ + Cinᵀ y = 0 with beqᵀ μ + dinᵀ y < 0.
TEST(Qp, FarkasCertifiedInfeasible) {
  std::mt19937 rng(11);
  QpSolver s(10, 3, 30);
  for (int t = 0; t < 300; ++t) {
    const int n = uniformInt(rng, 1, 10), k = uniformInt(rng, 2, std::min(n + 1, 8)), extra = uniformInt(rng, 0, 12);
    const bool withEq = (t % 3 == 0);
    Problem p;
    p.H = randomSpd(n, rng);
    p.g = randomVector(n, rng, 3.0);
    // Certificate rows: k inequalities (the last one closes the cone), or k-1 inequalities and an equality.
    MatX C = randomMatrix(k, n, rng);
    VecX d = randomVector(k, rng);
    VecX y(k);
    for (int i = 0; i < k; ++i) y[i] = uniform(rng, 0.2, 2.0);
    if (withEq) y[k - 1] = normal(rng) > 0 ? uniform(rng, 0.5, 2.0) : -uniform(rng, 0.5, 2.0);  // μ, free sign
    const double delta = uniform(rng, 0.1, 1.0);
    C.row(k - 1) = -(y.head(k - 1).transpose() * C.topRows(k - 1)) / y[k - 1];
    d[k - 1] = (-delta - y.head(k - 1).dot(d.head(k - 1))) / y[k - 1];
    const int nIneqCert = withEq ? k - 1 : k;
    const int nin = nIneqCert + extra;
    p.Cin.resize(nin, n);
    p.din.resize(nin);
    p.Cin.topRows(nIneqCert) = C.topRows(nIneqCert);
    p.din.head(nIneqCert) = d.head(nIneqCert);
    for (int i = nIneqCert; i < nin; ++i) {
      p.Cin.row(i) = randomVector(n, rng).transpose();
      p.din[i] = uniform(rng, -1.0, 3.0);
    }
    if (withEq) {
      p.Aeq = C.bottomRows(1);
      p.beq = d.tail(1);
    } else {
      p.Aeq.resize(0, n);
      p.beq.resize(0);
    }
    // Shuffle the inequality rows.
    std::vector<int> perm(nin);
    for (int i = 0; i < nin; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    const MatX C0 = p.Cin;
    const VecX d0 = p.din;
    for (int i = 0; i < nin; ++i) {
      p.Cin.row(i) = C0.row(perm[i]);
      p.din[i] = d0[perm[i]];
    }
    VecX x = VecX::Constant(n, -7.0);
    EXPECT_EQ(solve(s, p, x), QpStatus::Infeasible) << "trial " << t << " n " << n << " k " << k;
    EXPECT_TRUE((x.array() == -7.0).all()) << "trial " << t;
  }
}

TEST(Qp, InconsistentEqualitiesAreInfeasibleConsistentOnesSolve) {
  std::mt19937 rng(12);
  QpSolver s(6, 4, 4);
  for (int t = 0; t < 50; ++t) {
    const int n = uniformInt(rng, 2, 6);
    Problem p = randomFeasible(n, 2, 4, rng);
    // Third row = first + second: consistent right-hand side.
    p.Aeq.conservativeResize(3, n);
    p.beq.conservativeResize(3);
    p.Aeq.row(2) = p.Aeq.row(0) + p.Aeq.row(1);
    p.beq[2] = p.beq[0] + p.beq[1];
    Problem reduced = p;
    reduced.Aeq = p.Aeq.topRows(2);
    reduced.beq = p.beq.head(2);
    VecX x(n), xr(n);
    ASSERT_EQ(solve(s, reduced, xr), QpStatus::Optimal);
    ASSERT_EQ(solve(s, p, x), QpStatus::Optimal) << "consistent redundant equality, trial " << t;
    EXPECT_LE((x - xr).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, xr.lpNorm<Eigen::Infinity>()));
    EXPECT_EQ(s.equalityMultipliers()[2], 0.0);  // documented: the redundant row gets μ = 0
    expectKkt(p, s, x, 1e-8, "redundant equality");
    // Now inconsistent.
    p.beq[2] += 1.0;
    VecX y = VecX::Constant(n, 3.0);
    EXPECT_EQ(solve(s, p, y), QpStatus::Infeasible) << "trial " << t;
    EXPECT_TRUE((y.array() == 3.0).all());
  }
  // More equalities than variables, consistent (x fully pinned) and inconsistent.
  QpSolver s2(2, 4, 0);
  MatX A(4, 2);
  A << 1, 0, 0, 1, 1, 1, 2, -1;
  const VecX xp = (VecX(2) << 0.3, -0.7).finished();
  VecX b = A * xp, x(2);
  ASSERT_EQ(s2.solve(MatX::Identity(2, 2), VecX::Zero(2), A, b, MatX(0, 2), VecX(0), x), QpStatus::Optimal);
  EXPECT_LE((x - xp).lpNorm<Eigen::Infinity>(), 1e-12);
  b[3] += 1e-3;
  EXPECT_EQ(s2.solve(MatX::Identity(2, 2), VecX::Zero(2), A, b, MatX(0, 2), VecX(0), x), QpStatus::Infeasible);
}

// 5. Invalid input, positive definiteness, iteration limit.
TEST(Qp, InvalidInput) {
  QpSolver s(3, 2, 4);
  const MatX H = MatX::Identity(3, 3);
  const VecX g = VecX::Ones(3);
  const MatX A = MatX::Ones(1, 3);
  const VecX b = -VecX::Ones(1);
  const MatX C = MatX::Identity(3, 3);
  const VecX d = VecX::Zero(3);
  VecX x = VecX::Constant(3, 5.0);
  auto untouched = [&] { return (x.array() == 5.0).all(); };
  ASSERT_EQ(s.solve(H, g, A, b, C, d, x), QpStatus::Optimal);  // the baseline is valid
  x.setConstant(5.0);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    MatX Hb = H;
    Hb(1, 1) = bad;
    EXPECT_EQ(s.solve(Hb, g, A, b, C, d, x), QpStatus::InvalidInput);
    Hb = H;
    Hb(0, 2) = bad;  // upper triangle too (the factorization reads only the lower one)
    EXPECT_EQ(s.solve(Hb, g, A, b, C, d, x), QpStatus::InvalidInput);
    VecX gb = g;
    gb[2] = bad;
    EXPECT_EQ(s.solve(H, gb, A, b, C, d, x), QpStatus::InvalidInput);
    MatX Ab = A;
    Ab(0, 1) = bad;
    EXPECT_EQ(s.solve(H, g, Ab, b, C, d, x), QpStatus::InvalidInput);
    VecX bb = b;
    bb[0] = bad;
    EXPECT_EQ(s.solve(H, g, A, bb, C, d, x), QpStatus::InvalidInput);
    MatX Cb = C;
    Cb(2, 0) = bad;
    EXPECT_EQ(s.solve(H, g, A, b, Cb, d, x), QpStatus::InvalidInput);
    VecX db = d;
    db[1] = bad;
    EXPECT_EQ(s.solve(H, g, A, b, C, db, x), QpStatus::InvalidInput);
    EXPECT_TRUE(untouched());
  }
  // Size mismatches.
  VecX x2(2);
  EXPECT_EQ(s.solve(H, g, A, b, C, d, x2), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(MatX::Identity(3, 2), g, A, b, C, d, x), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(H, VecX::Ones(2), A, b, C, d, x), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(H, g, MatX::Ones(1, 2), b, C, d, x), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(H, g, A, VecX::Ones(2), C, d, x), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(H, g, A, b, MatX::Identity(3, 2), d, x), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(H, g, A, b, C, VecX::Zero(2), x), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(MatX(0, 0), VecX(0), MatX(0, 0), VecX(0), MatX(0, 0), VecX(0), x2.head(0)),
            QpStatus::InvalidInput);
  // Beyond capacity (everything consistent, just too big).
  VecX x4 = VecX::Zero(4);
  EXPECT_EQ(s.solve(MatX::Identity(4, 4), VecX::Ones(4), MatX(0, 4), VecX(0), MatX(0, 4), VecX(0), x4),
            QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(H, g, MatX::Identity(3, 3), VecX::Zero(3), C, d, x), QpStatus::InvalidInput);
  EXPECT_EQ(s.solve(H, g, A, b, MatX::Ones(5, 3), VecX::Ones(5), x), QpStatus::InvalidInput);
  // Asymmetric H, bad settings.
  MatX Ha = H;
  Ha(0, 1) = 0.5;
  EXPECT_EQ(s.solve(Ha, g, A, b, C, d, x), QpStatus::InvalidInput);
  QpSettings bad;
  bad.tolerance = -1.0;
  s.setSettings(bad);
  EXPECT_EQ(s.solve(H, g, A, b, C, d, x), QpStatus::InvalidInput);
  s.setSettings(QpSettings());
  EXPECT_TRUE(untouched());
  EXPECT_EQ(s.status(), QpStatus::InvalidInput);
  // Finite data that overflows inside the solve (x = -H⁻¹ g beyond the double range).
  EXPECT_EQ(s.solve(1e-300 * H, VecX::Constant(3, 1e300), A, b, C, d, x), QpStatus::InvalidInput);
  EXPECT_TRUE(untouched());
  // Zero-capacity solver never crashes.
  QpSolver none(0, 0, 0);
  EXPECT_EQ(none.solve(H, g, A, b, C, d, x), QpStatus::InvalidInput);
  EXPECT_TRUE(untouched());
}

TEST(Qp, NotPositiveDefinite) {
  QpSolver s(3, 0, 1);
  VecX x = VecX::Constant(3, 9.0);
  const VecX g = VecX::Ones(3);
  const MatX C = MatX::Ones(1, 3);
  const VecX d = VecX::Ones(1);
  MatX H = VecX(Eigen::Vector3d(1.0, -1.0, 2.0)).asDiagonal();  // indefinite
  EXPECT_EQ(s.solve(H, g, MatX(0, 3), VecX(0), C, d, x), QpStatus::NotPositiveDefinite);
  H = VecX(Eigen::Vector3d(1.0, 0.0, 2.0)).asDiagonal();  // singular (zero pivot)
  EXPECT_EQ(s.solve(H, g, MatX(0, 3), VecX(0), C, d, x), QpStatus::NotPositiveDefinite);
  const MatX B = (MatX(2, 3) << 1, 2, 3, -1, 0.5, 2).finished();
  H = B.transpose() * B;  // rank 2, singular only through round-off
  EXPECT_EQ(s.solve(H, g, MatX(0, 3), VecX(0), C, d, x), QpStatus::NotPositiveDefinite);
  EXPECT_EQ(s.solve(MatX::Zero(3, 3), g, MatX(0, 3), VecX(0), C, d, x), QpStatus::NotPositiveDefinite);
  EXPECT_EQ(s.solve(-MatX::Identity(3, 3), g, MatX(0, 3), VecX(0), C, d, x), QpStatus::NotPositiveDefinite);
  EXPECT_TRUE((x.array() == 9.0).all());
  EXPECT_FALSE(s.hasHessian());
  EXPECT_EQ(s.setHessian(H), QpStatus::NotPositiveDefinite);
  EXPECT_EQ(s.solve(g, MatX(0, 3), VecX(0), C, d, x), QpStatus::InvalidInput);  // no factor to reuse
}

TEST(Qp, IterationLimit) {
  QpSolver s(3, 0, 3, [] {
    QpSettings st;
    st.maxIterations = 1;
    return st;
  }());
  const MatX H = MatX::Identity(3, 3);
  const VecX g = -VecX::Constant(3, 2.0);  // unconstrained x = (2, 2, 2)
  const MatX C = MatX::Identity(3, 3);
  const VecX d = VecX::Ones(3);  // x ≤ 1: three additions needed
  VecX x = VecX::Constant(3, -1.0);
  EXPECT_EQ(s.solve(H, g, MatX(0, 3), VecX(0), C, d, x), QpStatus::IterationLimit);
  EXPECT_EQ(s.iterations(), 1);
  EXPECT_TRUE((x.array() == -1.0).all());
  s.setSettings(QpSettings());
  ASSERT_EQ(s.solve(H, g, MatX(0, 3), VecX(0), C, d, x), QpStatus::Optimal);
  EXPECT_EQ(s.iterations(), 3);
  EXPECT_LE((x - VecX::Ones(3)).lpNorm<Eigen::Infinity>(), 1e-14);
  EXPECT_STREQ(toString(QpStatus::IterationLimit), "IterationLimit");
  EXPECT_STREQ(toString(QpStatus::Optimal), "Optimal");
}

// 6. Warm start and the reused Hessian factor. Warm start only reorders which violated constraint is added
// next, so the solution must not change; it saves the drops a cold start makes, which on a slowly changing
// sequence shows as fewer iterations per sequence (a single solve can occasionally take a few more: adding a
// previously active row that is no longer active costs an add and a drop, so the per-solve count is not
// monotone and is only reported).
TEST(Qp, WarmStartSameSolutionFewerIterations) {
  std::mt19937 rng(21);
  int coldTotal = 0, warmTotal = 0, worseSolves = 0;
  for (int seq = 0; seq < 20; ++seq) {
    const int n = uniformInt(rng, 4, 15), neq = uniformInt(rng, 0, n / 3), nin = uniformInt(rng, n, 3 * n);
    const Problem base = randomFeasible(n, neq, nin, rng);
    const VecX dg = randomVector(n, rng), dd = randomVector(nin, rng).cwiseAbs();
    QpSolver cold(n, neq, nin), warm(n, neq, nin);
    warm.setWarmStart(true);
    int coldSeq = 0, warmSeq = 0;
    for (int k = 0; k < 50; ++k) {
      Problem p = base;
      const double s = 0.02 * k;
      p.g += std::sin(s) * base.g.norm() * dg / dg.norm();
      p.din += (1.0 - std::cos(s)) * dd;  // only loosens: stays feasible
      VecX xc(n), xw(n);
      ASSERT_EQ(solve(cold, p, xc), QpStatus::Optimal);
      ASSERT_EQ(solve(warm, p, xw), QpStatus::Optimal);
      EXPECT_LE((xc - xw).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, xc.lpNorm<Eigen::Infinity>()));
      EXPECT_LE(std::abs(cold.objective() - warm.objective()), 1e-9 * std::max(1.0, std::abs(cold.objective())));
      // Agreeing is not enough (both could be wrong the same way): each must be optimal on its own.
      expectKkt(p, cold, xc, 1e-8, "cold start");
      expectKkt(p, warm, xw, 1e-8, "warm start");
      coldSeq += cold.iterations();
      warmSeq += warm.iterations();
      if (warm.iterations() > cold.iterations()) ++worseSolves;
    }
    EXPECT_LE(warmSeq, coldSeq) << "sequence " << seq;
    coldTotal += coldSeq;
    warmTotal += warmSeq;
  }
  EXPECT_LT(warmTotal, coldTotal);
  RecordProperty("cold_iterations", coldTotal);
  RecordProperty("warm_iterations", warmTotal);
  RecordProperty("warm_worse_solves", worseSolves);
  std::printf("warm start: %d iterations vs %d cold over 1000 solves (%d single solves took more)\n", warmTotal,
              coldTotal, worseSolves);
}

TEST(Qp, ReusedHessianFactorGivesTheSameSolution) {
  std::mt19937 rng(22);
  QpSolver a(12, 4, 30), b(12, 4, 30);
  const Problem base = randomFeasible(12, 3, 30, rng);
  ASSERT_EQ(b.setHessian(base.H), QpStatus::Optimal);
  EXPECT_TRUE(b.hasHessian());
  EXPECT_EQ(b.hessianSize(), 12);
  for (int k = 0; k < 20; ++k) {
    Problem p = base;
    p.g += 0.1 * k * randomVector(12, rng);
    VecX xa(12), xb(12);
    ASSERT_EQ(solve(a, p, xa), QpStatus::Optimal);
    ASSERT_EQ(b.solve(p.g, p.Aeq, p.beq, p.Cin, p.din, xb), QpStatus::Optimal);
    EXPECT_LE((xa - xb).lpNorm<Eigen::Infinity>(), 1e-12 * std::max(1.0, xa.lpNorm<Eigen::Infinity>()));
    EXPECT_NEAR(a.objective(), b.objective(), 1e-12 * std::max(1.0, std::abs(a.objective())));
    expectKkt(p, b, xb, 1e-8, "reused factor");
  }
  VecX x5(5);
  EXPECT_EQ(b.solve(VecX::Zero(5), MatX(0, 5), VecX(0), MatX(0, 5), VecX(0), x5), QpStatus::InvalidInput);
}

// 7. Degenerate constraint sets.
TEST(Qp, DuplicatedConstraints) {
  std::mt19937 rng(31);
  QpSolver s(8, 8, 48);
  for (int t = 0; t < 100; ++t) {
    const int n = uniformInt(rng, 2, 8);
    Problem p = randomFeasible(n, uniformInt(rng, 0, n / 2), uniformInt(rng, 1, 2 * n), rng);
    VecX xref(n);
    ASSERT_EQ(solve(s, p, xref), QpStatus::Optimal);
    const VecX lamRef = s.inequalityMultipliers();
    // Every inequality three times, every equality twice.
    Problem q = p;
    const int nin = static_cast<int>(p.Cin.rows()), neq = static_cast<int>(p.Aeq.rows());
    q.Cin.resize(3 * nin, n);
    q.din.resize(3 * nin);
    q.Cin << p.Cin, p.Cin, p.Cin;
    q.din << p.din, p.din, p.din;
    q.Aeq.resize(2 * neq, n);
    q.beq.resize(2 * neq);
    q.Aeq << p.Aeq, p.Aeq;
    q.beq << p.beq, p.beq;
    VecX x(n);
    ASSERT_EQ(solve(s, q, x), QpStatus::Optimal) << "trial " << t;
    EXPECT_LE((x - xref).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, xref.lpNorm<Eigen::Infinity>()));
    expectKkt(q, s, x, 1e-8, "duplicated");
    const VecX lam = s.inequalityMultipliers();
    for (int i = 0; i < nin; ++i)  // the copies share the original multiplier
      EXPECT_NEAR(lam[i] + lam[nin + i] + lam[2 * nin + i], lamRef[i], 1e-8 * std::max(1.0, lamRef[i]));
  }
}

TEST(Qp, ZeroRows) {
  std::mt19937 rng(32);
  QpSolver s(6, 4, 20);
  for (int t = 0; t < 50; ++t) {
    const int n = uniformInt(rng, 1, 6);
    const Problem p = randomFeasible(n, uniformInt(rng, 0, n / 2), uniformInt(rng, 0, 2 * n), rng);
    VecX xref(n);
    ASSERT_EQ(solve(s, p, xref), QpStatus::Optimal);
    Problem q = p;
    const int nin = static_cast<int>(p.Cin.rows());
    q.Cin.conservativeResize(nin + 2, n);
    q.din.conservativeResize(nin + 2);
    q.Cin.bottomRows(2).setZero();
    q.din[nin] = 0.0;  // 0 ≤ 0
    q.din[nin + 1] = uniform(rng, 0.0, 5.0);
    VecX x(n);
    ASSERT_EQ(solve(s, q, x), QpStatus::Optimal);
    EXPECT_LE((x - xref).lpNorm<Eigen::Infinity>(), 1e-12 * std::max(1.0, xref.lpNorm<Eigen::Infinity>()));
    EXPECT_EQ(s.inequalityMultipliers()[nin], 0.0);
    q.din[nin + 1] = -uniform(rng, 1e-6, 5.0);  // 0 ≤ negative
    x.setConstant(1.5);
    EXPECT_EQ(solve(s, q, x), QpStatus::Infeasible);
    EXPECT_TRUE((x.array() == 1.5).all());
    // A zero equality row: 0 = 0 is redundant, 0 = 1 is inconsistent.
    Problem e = p;
    const int neq = static_cast<int>(p.Aeq.rows());
    e.Aeq.conservativeResize(neq + 1, n);
    e.beq.conservativeResize(neq + 1);
    e.Aeq.bottomRows(1).setZero();
    e.beq[neq] = 0.0;
    ASSERT_EQ(solve(s, e, x), QpStatus::Optimal);
    EXPECT_LE((x - xref).lpNorm<Eigen::Infinity>(), 1e-12 * std::max(1.0, xref.lpNorm<Eigen::Infinity>()));
    e.beq[neq] = 1.0;
    EXPECT_EQ(solve(s, e, x), QpStatus::Infeasible);
  }
}

// A degenerate vertex: many rows through one point, the unconstrained minimum far beyond it, with a
// well- and an ill-conditioned H (the redundant tight rows must not be mistaken for an infeasibility).
TEST(Qp, DegenerateVertex) {
  QpSolver s(2, 0, 12);
  const VecX x0 = (VecX(2) << 1.0, -2.0).finished();
  for (int c = 0; c < 2; ++c) {
    const MatX H = c == 0 ? MatX::Identity(2, 2) : MatX(VecX((VecX(2) << 1e4, 1e-4).finished()).asDiagonal());
    const VecX g = -H * (x0 + VecX::Constant(2, 1e6));  // unconstrained minimum at x0 + (1e6, 1e6)
    Problem p;
    p.H = H;
    p.g = g;
    p.Aeq.resize(0, 2);
    p.beq.resize(0);
    p.Cin.resize(12, 2);
    for (int k = 0; k < 12; ++k) {
      const double th = -0.1 + (1.5707963267948966 + 0.2) * k / 11.0;
      p.Cin(k, 0) = std::cos(th);
      p.Cin(k, 1) = std::sin(th);
    }
    p.din = p.Cin * x0;
    VecX x(2);
    ASSERT_EQ(solve(s, p, x), QpStatus::Optimal) << "case " << c;
    EXPECT_LE((x - x0).lpNorm<Eigen::Infinity>(), 1e-9) << "case " << c;
    expectKkt(p, s, x, 1e-8, "degenerate vertex");
  }
}

// Problems whose sizes change from call to call on one solver, against a fresh solver each time.
TEST(Qp, VaryingSizesMatchAFreshSolver) {
  std::mt19937 rng(41);
  QpSolver shared(15, 5, 40);
  shared.setWarmStart(true);  // stale active sets of other sizes must be harmless
  for (int t = 0; t < 200; ++t) {
    const int n = uniformInt(rng, 1, 15), neq = uniformInt(rng, 0, std::min(5, n / 2)), nin = uniformInt(rng, 0, 40);
    const Problem p = randomFeasible(n, neq, nin, rng);
    QpSolver fresh(n, neq, nin);
    VecX xs(n), xf(n);
    ASSERT_EQ(solve(shared, p, xs), QpStatus::Optimal);
    ASSERT_EQ(solve(fresh, p, xf), QpStatus::Optimal);
    EXPECT_LE((xs - xf).lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, xf.lpNorm<Eigen::Infinity>()));
    expectKkt(p, shared, xs, 1e-8, "shared solver");
    expectKkt(p, fresh, xf, 1e-8, "fresh solver");
  }
}
