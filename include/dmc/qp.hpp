// Dense strictly-convex quadratic programming: the Goldfarb–Idnani dual active-set method.
//
//   minimize  ½ xᵀ H x + gᵀ x   subject to   Aeq x = beq  (neq rows),   Cin x ≤ din  (nin rows)
//
// H must be symmetric positive definite. The method starts at the unconstrained minimum x = -H⁻¹ g (dual
// feasible with every multiplier zero), adds the equalities, then repeatedly picks the most violated
// inequality (largest violation / ‖Cinᵢ‖₂) and moves primal and dual variables together until that row is
// satisfied, dropping active inequalities whose multipliers would turn negative on the way. Every point
// reached after an addition is optimal for the constraints active at it, so the first one that violates
// nothing is the (unique) solution.
//
// Factorization (the standard GI one): H = L Lᵀ, J = L⁻ᵀ Q and Jᵀ N = [R; 0], where N holds the normals of
// the q active constraints as columns and R is q×q upper triangular. Adding or dropping a constraint updates
// J and R with Givens rotations (O(n²) each); nothing is refactorized inside a solve. After each addition
// x and the multipliers are recomputed from J and R (rather than accumulated step by step), which keeps
// them accurate when the unconstrained minimum is far from the solution.
//
// Multipliers: the Lagrangian is ½ xᵀ H x + gᵀ x + μᵀ (Aeq x - beq) + λᵀ (Cin x - din), so at the solution
//   H x + g + Aeqᵀ μ + Cinᵀ λ = 0,   λ ≥ 0,   λᵢ (Cin x - din)ᵢ = 0.
//
// Tolerances (QpSettings). Inequality row i counts as violated when
//   (Cin x - din)ᵢ > tolerance · max(1, |dinᵢ|, ‖Cinᵢ‖₁ ‖x‖∞),
// i.e. relative to the magnitude of the terms summed in the row (invariant to scaling the row, absolute
// below 1). A row whose normal n is linearly dependent on the active normals (the part of L⁻¹ n orthogonal
// to them is below dependencyTolerance · ‖L⁻¹ n‖) satisfies n = -N_A r; its residual at any point on the
// active constraints is then b + b_Aᵀ r (in magnitude), and it is judged against
// tolerance · max(1, |b| + Σ |r_j b_j|), the round-off scale of that combination:
// * equality rows: consistent → skipped (μ = 0 for that row: consistent redundant equalities, including zero
//   rows with beq = 0 and duplicates, solve normally and the multiplier goes to the first copy);
//   inconsistent → Infeasible;
// * inequality rows that no active multiplier can make room for: within round-off → skipped until the next
//   drop (a degenerate vertex or an ill-conditioned H, not an infeasibility); otherwise → Infeasible (this is
//   the GI test: no primal step direction and no dual step bound). A zero row with din < -tolerance is
//   Infeasible, with din ≥ 0 always satisfied.
// So feasible problems whose constraints conflict by less than about tolerance × row scale may be reported
// Optimal (with that violation in maxViolation()), and conflicts larger than that are Infeasible.
//
// Allocation: every buffer is allocated in the constructor for the capacities given there; setHessian() and
// solve() never allocate, never throw and always terminate (the iteration cap gives IterationLimit). Pass
// plain MatX/VecX (or blocks with unit inner stride); an argument Eigen::Ref cannot map, such as a product
// expression or a transposed matrix, is copied into a temporary by Eigen at the call site.
//
// Limits: n ≥ 1; H is rejected as NotPositiveDefinite when a Cholesky pivot falls below 1e-13 of its diagonal
// entry; accuracy degrades with cond(H) (random tests: KKT residuals ≤ 2e-9 relative up to cond ≈ 1e13).
// Cost per addition or drop is O(n² + n·nin); meant for the small dense QPs of the whole-body layer.
#pragma once

#include <dmc/spatial.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dmc {

enum class QpStatus {
  Optimal,              ///< x is the solution.
  Infeasible,           ///< the constraints have no common point (or equalities are inconsistent).
  IterationLimit,       ///< QpSettings::maxIterations active-set changes did not reach the optimum.
  InvalidInput,         ///< sizes mismatched or beyond the capacities, NaN/Inf, asymmetric H, bad settings
                        ///< (also: finite data so large that the computation overflowed).
  NotPositiveDefinite,  ///< H is indefinite or (numerically) singular.
};

inline const char* toString(QpStatus s) {
  switch (s) {
    case QpStatus::Optimal: return "Optimal";
    case QpStatus::Infeasible: return "Infeasible";
    case QpStatus::IterationLimit: return "IterationLimit";
    case QpStatus::InvalidInput: return "InvalidInput";
    case QpStatus::NotPositiveDefinite: return "NotPositiveDefinite";
  }
  return "Unknown";
}

struct QpSettings {
  /// Cap on active-set changes (each equality or inequality added, each inequality dropped) per solve.
  /// ≤ 0: automatic, 10 · (n + neq + nin) + 10.
  int maxIterations = -1;
  /// Feasibility tolerance, relative to the row scale max(1, |bᵢ|, ‖aᵢ‖₁ ‖x‖∞) (see the file comment).
  /// Complementarity is exact by construction: λᵢ > 0 only for rows held active (residual 0 up to round-off).
  double tolerance = 1e-10;
  /// Relative threshold below which a constraint normal counts as linearly dependent on the active set.
  double dependencyTolerance = 1e-10;
};

class QpSolver {
 public:
  using ConstMatRef = Eigen::Ref<const MatX>;
  using ConstVecRef = Eigen::Ref<const VecX>;
  using VecRef = Eigen::Ref<VecX>;
  using VecXi = Eigen::VectorXi;

  /// Allocates every buffer for problems of up to these sizes (negative capacities count as 0).
  QpSolver(int maxVariables, int maxEqualities, int maxInequalities, const QpSettings& settings = QpSettings())
      : nCap_(std::max(maxVariables, 0)),
        eqCap_(std::max(maxEqualities, 0)),
        inCap_(std::max(maxInequalities, 0)),
        settings_(settings),
        L_(MatX::Zero(nCap_, nCap_)),
        Linv_(MatX::Zero(nCap_, nCap_)),
        J_(MatX::Zero(nCap_, nCap_)),
        R_(MatX::Zero(nCap_, nCap_)),
        x_(VecX::Zero(nCap_)),
        np_(VecX::Zero(nCap_)),
        d_(VecX::Zero(nCap_)),
        z_(VecX::Zero(nCap_)),
        r_(VecX::Zero(nCap_)),
        u_(VecX::Zero(nCap_)),
        w_(VecX::Zero(nCap_)),
        bAct_(VecX::Zero(nCap_)),
        active_(VecXi::Zero(nCap_)),
        activeOut_(VecXi::Zero(nCap_)),
        prevActive_(VecXi::Zero(nCap_)),
        inActive_(VecXi::Zero(inCap_)),
        slack_(VecX::Zero(inCap_)),
        rowL1_(VecX::Zero(inCap_)),
        rowInvL2_(VecX::Zero(inCap_)),
        eqRes_(VecX::Zero(eqCap_)),
        mu_(VecX::Zero(eqCap_)),
        lambda_(VecX::Zero(inCap_)) {}

  int maxVariables() const { return nCap_; }
  int maxEqualities() const { return eqCap_; }
  int maxInequalities() const { return inCap_; }

  const QpSettings& settings() const { return settings_; }
  void setSettings(const QpSettings& s) { settings_ = s; }

  /// Warm start: when on, each solve first adds those inequalities that were active at the last Optimal
  /// solve (same row indices, any of them ≥ nin ignored) and are violated, most violated first. The dual
  /// method reaches the same unique optimum whatever violated row it picks, so this changes only the path
  /// (iteration count), never the solution. It can only save drops (a single solve may even take a few more
  /// changes): on the contact benchmark it cuts 7.0 to 5.4 changes per solve (~0.5 us); on random
  /// slowly-changing sequences it saves ~8 %; when a cold start makes no drops it gains nothing.
  void setWarmStart(bool on) { warmStart_ = on; }
  bool warmStart() const { return warmStart_; }
  /// Forgets the remembered active set (the next warm-started solve behaves like a cold one).
  void resetWarmStart() { prevCount_ = 0; }

  /// Factorizes H (only its lower triangle is used; it must be symmetric to 1e-9 relative) and keeps the
  /// factor for solve() without H. Returns Optimal on success, else InvalidInput or NotPositiveDefinite (and
  /// the stored factor is invalidated). Never allocates.
  QpStatus setHessian(const ConstMatRef& H) {
    hasFactor_ = false;
    const int n = static_cast<int>(H.rows());
    if (n < 1 || n > nCap_ || H.cols() != n || !finite(H)) return QpStatus::InvalidInput;
    if (!symmetric(H)) return QpStatus::InvalidInput;
    return factorize(H);
  }
  bool hasHessian() const { return hasFactor_; }
  /// Size of the stored factor (0 when there is none).
  int hessianSize() const { return hasFactor_ ? nH_ : 0; }

  /// Solves the QP. Aeq/Cin with 0 rows may have 0 or n columns. On Optimal, x (size n) is the solution;
  /// on every other status x is left untouched, so the caller keeps its own fallback. Also stores H's factor
  /// (as setHessian) once the inputs have been validated.
  QpStatus solve(const ConstMatRef& H, const ConstVecRef& g, const ConstMatRef& Aeq, const ConstVecRef& beq,
                 const ConstMatRef& Cin, const ConstVecRef& din, VecRef x) {
    startCall();
    const int n = static_cast<int>(H.rows());
    if (H.cols() != n || !validate(n, g, Aeq, beq, Cin, din, x) || !finite(H) || !symmetric(H))
      return status_ = QpStatus::InvalidInput;
    hasFactor_ = false;
    const QpStatus f = factorize(H);
    if (f != QpStatus::Optimal) return status_ = f;
    return status_ = run(g, Aeq, beq, Cin, din, x);
  }

  /// Same, reusing the factor of the last successful setHessian()/solve(H, ...): for a caller whose H is
  /// unchanged (saves H's checks, the Cholesky factorization and L⁻¹; see bench/bench_qp.cpp for the gain).
  /// InvalidInput when there is no stored factor or its size is not g.size().
  QpStatus solve(const ConstVecRef& g, const ConstMatRef& Aeq, const ConstVecRef& beq, const ConstMatRef& Cin,
                 const ConstVecRef& din, VecRef x) {
    startCall();
    const int n = static_cast<int>(g.size());
    if (!hasFactor_ || n != nH_ || !validate(n, g, Aeq, beq, Cin, din, x)) return status_ = QpStatus::InvalidInput;
    return status_ = run(g, Aeq, beq, Cin, din, x);
  }

  /// Results of the last solve. Multipliers, active set, objective and violation are meaningful after Optimal
  /// only: after any other status the multiplier vectors and the active set are empty, objective() and
  /// maxViolation() are +inf.
  QpStatus status() const { return status_; }
  /// Active-set changes (constraint additions and drops) made by the last solve.
  int iterations() const { return iterations_; }
  /// μ (size neq): H x + g + Aeqᵀ μ + Cinᵀ λ = 0.
  ConstVecRef equalityMultipliers() const { return mu_.head(neqOut_); }
  /// λ ≥ 0 (size nin), zero for every inactive inequality.
  ConstVecRef inequalityMultipliers() const { return lambda_.head(ninOut_); }
  /// Indices (rows of Cin, ascending) of the inequalities active at the solution.
  Eigen::Ref<const VecXi> activeSet() const { return activeOut_.head(activeOutCount_); }
  /// max(|Aeq x - beq|∞, max(0, Cin x - din)) at the returned x (absolute, unscaled).
  double maxViolation() const { return maxViolation_; }
  /// ½ xᵀ H x + gᵀ x at the returned x.
  double objective() const { return objective_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  /// Smallest accepted Cholesky pivot relative to the corresponding diagonal entry of H.
  static constexpr double kMinPivotRatio = 1e-13;

  // sqrt(a² + b²) without std::hypot's cost (glibc's is ~20 ns), scaled only when squaring could over/underflow.
  static double norm2(double a, double b) {
    const double m = std::max(std::abs(a), std::abs(b));
    if (m > 1e150 || m < 1e-150) return std::hypot(a, b);
    return std::sqrt(a * a + b * b);
  }

  // No NaN or Inf (x·0 is 0 for every finite x); vectorizes, unlike DenseBase::allFinite().
  template <typename Derived>
  static bool finite(const Eigen::DenseBase<Derived>& m) {
    return m.size() == 0 || (m.derived().array() * 0.0).sum() == 0.0;
  }

  void startCall() {
    iterations_ = 0;
    neqOut_ = ninOut_ = activeOutCount_ = 0;
    maxViolation_ = objective_ = kInf;
  }

  static bool symmetric(const ConstMatRef& H) {
    const int n = static_cast<int>(H.rows());
    double scale = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(H(i, j)));
    const double tol = 1e-9 * std::max(scale, std::numeric_limits<double>::min());
    for (int j = 0; j < n; ++j)
      for (int i = j + 1; i < n; ++i)
        if (std::abs(H(i, j) - H(j, i)) > tol) return false;
    return true;
  }

  // Sizes against each other and the capacities, finiteness of everything but H, and the settings.
  bool validate(int n, const ConstVecRef& g, const ConstMatRef& Aeq, const ConstVecRef& beq, const ConstMatRef& Cin,
                const ConstVecRef& din, const VecRef& x) const {
    if (n < 1 || n > nCap_ || g.size() != n || x.size() != n) return false;
    const int neq = static_cast<int>(Aeq.rows()), nin = static_cast<int>(Cin.rows());
    if (neq > eqCap_ || nin > inCap_ || beq.size() != neq || din.size() != nin) return false;
    if (Aeq.cols() != n && !(neq == 0 && Aeq.cols() == 0)) return false;
    if (Cin.cols() != n && !(nin == 0 && Cin.cols() == 0)) return false;
    if (!std::isfinite(settings_.tolerance) || settings_.tolerance <= 0.0) return false;
    if (!std::isfinite(settings_.dependencyTolerance) || settings_.dependencyTolerance <= 0.0) return false;
    return finite(g) && finite(Aeq) && finite(beq) && finite(Cin) && finite(din);
  }

  // H = L Lᵀ (lower triangle of H, left-looking, column operations only), then L⁻¹.
  QpStatus factorize(const ConstMatRef& H) {
    const int n = static_cast<int>(H.rows());
    // Plain loops: at these sizes the per-call overhead of Eigen's dynamic-size segment operations dominates.
    for (int j = 0; j < n; ++j) {
      double* lj = L_.col(j).data();
      const double* hj = H.col(j).data();
      for (int i = j; i < n; ++i) lj[i] = hj[i];
      for (int k = 0; k < j; ++k) {
        const double* lk = L_.col(k).data();
        const double f = lk[j];
        for (int i = j; i < n; ++i) lj[i] -= f * lk[i];
      }
      const double s = lj[j];
      if (!(hj[j] > 0.0) || !(s > kMinPivotRatio * hj[j])) return QpStatus::NotPositiveDefinite;
      const double inv = 1.0 / std::sqrt(s);
      for (int i = j; i < n; ++i) lj[i] *= inv;
    }
    // Linv = L⁻¹ column by column (forward substitution in axpy form: no serial chain of divisions);
    // J0 = L⁻ᵀ is its transpose.
    for (int i = 0; i < n; ++i) w_[i] = 1.0 / L_(i, i);
    for (int c = 0; c < n; ++c) {
      double* m = Linv_.col(c).data();
      for (int i = 0; i < n; ++i) m[i] = 0.0;
      m[c] = 1.0;
      for (int k = c; k < n; ++k) {
        const double mk = (m[k] *= w_[k]);
        const double* lk = L_.col(k).data();
        for (int i = k + 1; i < n; ++i) m[i] -= lk[i] * mk;
      }
    }
    nH_ = n;
    hasFactor_ = true;
    return QpStatus::Optimal;
  }

  // ---- active-set algebra (n variables, q active constraints) ------------------------------------------

  // d = Jᵀ np; returns ‖d‖² and sets d2sq = ‖d(q..n)‖².
  double computeD(int n, double& d2sq) {
    d_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * np_.head(n);
    double d1sq = 0.0;
    for (int i = 0; i < q_; ++i) d1sq += d_[i] * d_[i];
    d2sq = 0.0;
    for (int i = q_; i < n; ++i) d2sq += d_[i] * d_[i];
    return d1sq + d2sq;
  }
  // z = -J2 d2 (primal direction; N_Aᵀ z = 0 and npᵀ z = -‖d2‖²).
  void computeZ(int n) {
    z_.head(n).setZero();
    for (int j = q_; j < n; ++j) {
      const double dj = d_[j];
      if (dj != 0.0) z_.head(n) -= dj * J_.col(j).head(n);
    }
  }
  // r = -R⁻¹ d1 (dual direction of the active multipliers).
  void computeR() {
    for (int i = q_ - 1; i >= 0; --i) {
      double t = d_[i];
      for (int k = i + 1; k < q_; ++k) t -= R_(i, k) * r_[k];
      r_[i] = t / R_(i, i);
    }
    for (int i = 0; i < q_; ++i) r_[i] = -r_[i];
  }

  // Rotates columns a, b of J: [Ja Jb] <- [c Ja + s Jb, -s Ja + c Jb].
  void rotateJ(int n, int a, int b, double c, double s) {
    double* ja = J_.col(a).data();
    double* jb = J_.col(b).data();
    for (int k = 0; k < n; ++k) {
      const double p = ja[k], t = jb[k];
      ja[k] = c * p + s * t;
      jb[k] = -s * p + c * t;
    }
  }

  // Appends constraint id (normal in np_, right-hand side rhs, d = Jᵀ np already computed).
  void addConstraint(int n, int id, double rhs) {
    for (int j = n - 1; j > q_; --j) {  // zero d(q+1..n) from the bottom up
      const double a = d_[j - 1], b = d_[j];
      if (b == 0.0) continue;
      const double h = norm2(a, b), c = a / h, s = b / h;
      d_[j - 1] = h;
      d_[j] = 0.0;
      rotateJ(n, j - 1, j, c, s);
    }
    for (int i = 0; i <= q_; ++i) R_(i, q_) = d_[i];
    active_[q_] = id;
    bAct_[q_] = rhs;
    ++q_;
  }

  // After a full step the iterate is the solution of the equality-constrained problem on the active set;
  // (x, u) are recomputed from the factors instead of being accumulated over the steps, which removes the
  // cancellation error of x = x_unconstrained + Σ t z when the unconstrained minimum is far away. With
  // y = J⁻¹ x (so JᵀHJ = I): y1 = R⁻ᵀ b_A, y2 = -J2ᵀ g, x = J y, u = -R⁻¹ (y1 + J1ᵀ g).
  void refreshIterate(int n, const ConstVecRef& g) {
    w_.head(n).noalias() = J_.topLeftCorner(n, n).transpose() * g;  // Jᵀ g
    for (int i = 0; i < q_; ++i) {  // r_ <- y1 = R⁻ᵀ b_A (forward substitution with Rᵀ)
      double t = bAct_[i];
      for (int k = 0; k < i; ++k) t -= R_(k, i) * r_[k];
      r_[i] = t / R_(i, i);
    }
    for (int i = q_ - 1; i >= 0; --i) {  // u = -R⁻¹ (y1 + J1ᵀ g)
      double t = r_[i] + w_[i];
      for (int k = i + 1; k < q_; ++k) t += R_(i, k) * u_[k];
      u_[i] = -t / R_(i, i);
    }
    for (int i = qEq_; i < q_; ++i) u_[i] = std::max(u_[i], 0.0);
    for (int i = 0; i < q_; ++i) w_[i] = r_[i];
    for (int i = q_; i < n; ++i) w_[i] = -w_[i];
    x_.head(n).noalias() = J_.topLeftCorner(n, n) * w_.head(n);
  }

  // Removes the active constraint at position l (an inequality) and restores R to triangular form.
  void dropConstraint(int n, int l) {
    for (int j = l; j < q_ - 1; ++j) {
      active_[j] = active_[j + 1];
      u_[j] = u_[j + 1];
      bAct_[j] = bAct_[j + 1];
      for (int i = 0; i <= j + 1; ++i) R_(i, j) = R_(i, j + 1);
    }
    for (int i = 0; i < q_; ++i) R_(i, q_ - 1) = 0.0;
    for (int j = l; j < q_ - 1; ++j) {  // R(j+1, j) is the subdiagonal left by the shift
      const double a = R_(j, j), b = R_(j + 1, j);
      if (b == 0.0) continue;
      const double h = norm2(a, b), c = a / h, s = b / h;
      R_(j, j) = h;
      R_(j + 1, j) = 0.0;
      for (int k = j + 1; k < q_ - 1; ++k) {
        const double p = R_(j, k), t = R_(j + 1, k);
        R_(j, k) = c * p + s * t;
        R_(j + 1, k) = -s * p + c * t;
      }
      rotateJ(n, j, j + 1, c, s);
    }
    --q_;
  }

  // |b| + Σ |r_j b_j|: the magnitude of the terms in the combination b + b_Aᵀ r of right-hand sides.
  double combinationScale(double b) const {
    double s = std::abs(b);
    for (int j = 0; j < q_; ++j) s += std::abs(r_[j] * bAct_[j]);
    return s;
  }

  // Forgets the rows skipped as redundant (after a drop they may matter again).
  void clearSkipped(int nin, int& skipped) {
    if (skipped == 0) return;
    for (int i = 0; i < nin; ++i)
      if (inActive_[i] == 2) inActive_[i] = 0;
    skipped = 0;
  }

  void step(int n, double t) {
    x_.head(n) += t * z_.head(n);
    for (int i = 0; i < q_; ++i) {
      u_[i] += t * r_[i];
      if (i >= qEq_ && u_[i] < 0.0) u_[i] = 0.0;  // round-off at a blocking ratio
    }
  }

  // The method proper; inputs validated and H factorized (nH_ == n). Its phases: the unconstrained minimum,
  // the equalities, the inequality scales, the dual active-set loop over the inequalities, the results.
  QpStatus run(const ConstVecRef& g, const ConstMatRef& Aeq, const ConstVecRef& beq, const ConstMatRef& Cin,
               const ConstVecRef& din, VecRef xOut) {
    const int n = nH_;
    const int neq = static_cast<int>(Aeq.rows()), nin = static_cast<int>(Cin.rows());
    const int maxIt = settings_.maxIterations > 0 ? settings_.maxIterations : 10 * (n + neq + nin) + 10;
    startUnconstrained(n, g);
    int it = 0;
    QpStatus st = addEqualities(n, Aeq, beq, maxIt, it);
    if (st == QpStatus::Optimal) {
      if (q_ > 0) refreshIterate(n, g);  // the minimum on the equalities and its μ
      computeRowScales(n, Cin);
      st = addInequalities(n, g, Cin, din, neq, maxIt, it);
    }
    iterations_ = it;
    if (st != QpStatus::Optimal) return st;
    // Optimal: publish (unless finite data overflowed on the way, e.g. |g| ~ 1e300: then x stays untouched).
    if (!finite(x_.head(n))) return QpStatus::InvalidInput;
    xOut = x_.head(n);
    publishActiveSet(neq, nin);
    publishViolationAndObjective(n, g, Aeq, beq, nin);
    return QpStatus::Optimal;
  }

  double tolerance() const { return settings_.tolerance; }
  double dependencyTolerance2() const { return settings_.dependencyTolerance * settings_.dependencyTolerance; }

  // Unconstrained minimum x = -J0 J0ᵀ g = -H⁻¹ g with J0 = L⁻ᵀ; J = J0, nothing active.
  void startUnconstrained(int n, const ConstVecRef& g) {
    J_.topLeftCorner(n, n) = Linv_.topLeftCorner(n, n).transpose();
    w_.head(n).noalias() = Linv_.topLeftCorner(n, n) * g;
    x_.head(n).noalias() = -Linv_.topLeftCorner(n, n).transpose() * w_.head(n);
    q_ = qEq_ = 0;
  }

  // Equalities, in order, each with a full (signed) step; the iterate is only needed once they are all in.
  // Optimal when all are in (or skipped as consistent and redundant), else Infeasible or IterationLimit.
  QpStatus addEqualities(int n, const ConstMatRef& Aeq, const ConstVecRef& beq, int maxIt, int& it) {
    const int neq = static_cast<int>(Aeq.rows());
    for (int i = 0; i < neq; ++i) {
      np_.head(n) = Aeq.row(i).transpose();
      double d2sq = 0.0;
      const double dsq = computeD(n, d2sq);
      if (d2sq <= dependencyTolerance2() * dsq) {
        // Dependent on the equalities already in (or a zero row): a_i = -N_A r, so at any point satisfying
        // those, a_iᵀ x - b_i = -(b_i + b_Aᵀ r). Consistent within round-off of that combination: skip.
        computeR();
        double v = beq[i];
        for (int j = 0; j < q_; ++j) v += r_[j] * bAct_[j];
        if (std::abs(v) <= tolerance() * std::max(1.0, combinationScale(beq[i]))) continue;
        return QpStatus::Infeasible;
      }
      if (it >= maxIt) return QpStatus::IterationLimit;
      addConstraint(n, i, beq[i]);
      ++qEq_;
      ++it;
    }
    return QpStatus::Optimal;
  }

  // Inequality scales ‖Cinᵢ‖₁ and 1/‖Cinᵢ‖₂; every inequality inactive.
  void computeRowScales(int n, const ConstMatRef& Cin) {
    const int nin = static_cast<int>(Cin.rows());
    rowL1_.head(nin).setZero();
    rowInvL2_.head(nin).setZero();  // holds ‖Cinᵢ‖² until inverted below
    for (int j = 0; j < (nin > 0 ? n : 0); ++j) {
      const double* c = Cin.col(j).data();
      for (int i = 0; i < nin; ++i) {
        rowL1_[i] += std::abs(c[i]);
        rowInvL2_[i] += c[i] * c[i];
      }
    }
    for (int i = 0; i < nin; ++i) {
      rowInvL2_[i] = rowInvL2_[i] > 0.0 ? 1.0 / std::sqrt(rowInvL2_[i]) : 1.0;
      inActive_[i] = 0;
    }
  }

  // The dual loop: while an inactive inequality is violated, add the most violated one. Optimal when none
  // is (slack_ then holds Cin x - din at the final x), else Infeasible or IterationLimit.
  QpStatus addInequalities(int n, const ConstVecRef& g, const ConstMatRef& Cin, const ConstVecRef& din, int neq,
                           int maxIt, int& it) {
    int skipped = 0;  // rows marked 2 in inActive_
    for (;;) {
      const int p = mostViolated(n, Cin, din);
      if (p < 0) return QpStatus::Optimal;  // primal feasible: optimal
      const QpStatus st = addInequality(n, g, Cin, din, neq, p, maxIt, it, skipped);
      if (st != QpStatus::Optimal) return st;
    }
  }

  // The most violated inactive inequality (by distance |viol| / ‖Cinᵢ‖), the warm-start rows first; -1 for
  // none. Sets slack_ = Cin x - din.
  int mostViolated(int n, const ConstMatRef& Cin, const ConstVecRef& din) {
    const int nin = static_cast<int>(Cin.rows());
    if (nin > 0) {
      slack_.head(nin).noalias() = Cin * x_.head(n);
      slack_.head(nin) -= din;
    }
    const double xInf = x_.head(n).lpNorm<Eigen::Infinity>(), tol = tolerance();
    int p = -1;
    double best = 0.0;
    auto consider = [&](int i) {
      if (inActive_[i]) return;
      const double viol = slack_[i];
      if (!(viol > tol * std::max({1.0, std::abs(din[i]), rowL1_[i] * xInf}))) return;
      const double score = viol * rowInvL2_[i];
      if (p < 0 || score > best) {
        p = i;
        best = score;
      }
    };
    if (warmStart_)
      for (int k = 0; k < prevCount_; ++k)
        if (prevActive_[k] < nin) consider(prevActive_[k]);
    if (p < 0)
      for (int i = 0; i < nin; ++i) consider(i);
    return p;
  }

  // The first active inequality whose multiplier reaches zero along r (the partial, dual step): its position
  // k (-1 for none) and step t1 (+inf for none).
  int firstBlocking(double& t1) const {
    t1 = kInf;
    int k = -1;
    for (int j = qEq_; j < q_; ++j)
      if (r_[j] < 0.0) {
        const double ratio = u_[j] / -r_[j];
        if (ratio < t1) {
          t1 = ratio;
          k = j;
        }
      }
    return k;
  }

  // Moves primal and dual variables until violated row p is satisfied, dropping the active inequalities
  // whose multipliers reach zero on the way. Optimal when p is active (or skipped as redundant within
  // round-off), else Infeasible or IterationLimit. The steps cannot be split further: each partial step
  // and drop changes the factors the next direction is computed from, so the loop is one piece.
  QpStatus addInequality(int n, const ConstVecRef& g, const ConstMatRef& Cin, const ConstVecRef& din, int neq, int p,
                         int maxIt, int& it, int& skipped) {
    const int nin = static_cast<int>(Cin.rows());
    np_.head(n) = Cin.row(p).transpose();
    double up = 0.0;  // multiplier of p while it is being added (recomputed with the others once p is in)
    // A partial step of length t that stops where active row k's multiplier reaches zero: drop k.
    auto partialStepAndDrop = [&](double t, int k) {
      step(n, t);
      up += t;
      inActive_[active_[k] - neq] = 0;
      dropConstraint(n, k);
      clearSkipped(nin, skipped);
      ++it;
    };
    for (;;) {
      if (it >= maxIt) return QpStatus::IterationLimit;
      const double viol = np_.head(n).dot(x_.head(n)) - din[p];
      double d2sq = 0.0;
      const double dsq = computeD(n, d2sq);
      const bool dependent = d2sq <= dependencyTolerance2() * dsq;
      computeR();
      double t1;
      const int k = firstBlocking(t1);
      if (dependent) {
        if (k < 0) {
          // No primal direction and no dual bound: np = -N_A r with r ≥ 0 on the inequalities, a Farkas
          // certificate whose value is the violation. Within round-off of that combination (degenerate
          // vertex, ill-conditioned H) p is redundant with the active set: skip it until the next drop
          // (only before any step towards p: afterwards the multipliers already carry p's term).
          if (up == 0.0 && viol <= tolerance() * std::max(1.0, combinationScale(din[p]))) {
            inActive_[p] = 2;
            ++skipped;
            return QpStatus::Optimal;
          }
          return QpStatus::Infeasible;  // otherwise the constraints are infeasible
        }
        z_.head(n).setZero();
        partialStepAndDrop(t1, k);
        continue;
      }
      const double t2 = std::max(viol, 0.0) / d2sq;  // full step: p becomes active
      if (t2 <= t1) {
        addConstraint(n, neq + p, din[p]);
        inActive_[p] = 1;
        refreshIterate(n, g);
        ++it;
        return QpStatus::Optimal;
      }
      computeZ(n);
      partialStepAndDrop(t1, k);
    }
  }

  // μ, λ and the sorted active set of an Optimal solve; remembered for the next warm start.
  void publishActiveSet(int neq, int nin) {
    mu_.head(neq).setZero();
    lambda_.head(nin).setZero();
    activeOutCount_ = 0;
    for (int j = 0; j < q_; ++j) {
      if (j < qEq_) {
        mu_[active_[j]] = u_[j];
      } else {
        const int i = active_[j] - neq;
        lambda_[i] = u_[j];
        activeOut_[activeOutCount_++] = i;
      }
    }
    std::sort(activeOut_.data(), activeOut_.data() + activeOutCount_);
    prevCount_ = activeOutCount_;
    prevActive_.head(prevCount_) = activeOut_.head(prevCount_);
    neqOut_ = neq;
    ninOut_ = nin;
  }

  void publishViolationAndObjective(int n, const ConstVecRef& g, const ConstMatRef& Aeq, const ConstVecRef& beq,
                                    int nin) {
    const int neq = static_cast<int>(Aeq.rows());
    double viol = 0.0;
    if (neq > 0) {
      eqRes_.head(neq).noalias() = Aeq * x_.head(n);
      eqRes_.head(neq) -= beq;
      viol = eqRes_.head(neq).lpNorm<Eigen::Infinity>();
    }
    for (int i = 0; i < nin; ++i) viol = std::max(viol, slack_[i]);  // slack_ holds Cin x - din at this x
    maxViolation_ = viol;
    // ½ xᵀ H x = ½ ‖Lᵀ x‖².
    double quad = 0.0;
    for (int j = 0; j < n; ++j) {
      double t = 0.0;
      for (int i = j; i < n; ++i) t += L_(i, j) * x_[i];
      quad += t * t;
    }
    objective_ = 0.5 * quad + g.dot(x_.head(n));
  }

  int nCap_, eqCap_, inCap_;
  QpSettings settings_;
  bool warmStart_ = false;
  bool hasFactor_ = false;
  int nH_ = 0;
  int q_ = 0, qEq_ = 0;
  MatX L_, Linv_, J_, R_;
  VecX x_, np_, d_, z_, r_, u_, w_, bAct_;
  VecXi active_, activeOut_, prevActive_, inActive_;
  VecX slack_, rowL1_, rowInvL2_, eqRes_, mu_, lambda_;
  int prevCount_ = 0;
  QpStatus status_ = QpStatus::InvalidInput;
  int iterations_ = 0;
  int neqOut_ = 0, ninOut_ = 0, activeOutCount_ = 0;
  double maxViolation_ = kInf, objective_ = kInf;
};

}  // namespace dmc
