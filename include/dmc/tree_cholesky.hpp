// Sparse factorization of a joint-space mass matrix that exploits the kinematic tree (Featherstone's
// LTDL, "Rigid Body Dynamics Algorithms", sec. 6.5): M = L^T D L with L unit lower triangular whose only
// off-diagonal entries L(k, i) are at velocity coordinates i that are ancestors of k. Entries between two
// branches are zero in M and stay zero in L, so no fill-in occurs and the factorization costs the sum of
// the squared depths instead of n^3 / 3 -- for a 39-coordinate humanoid about a tenth of a dense Cholesky.
//
// Why L^T D L (not L D L^T): eliminating from the leaves towards the root keeps the tree's sparsity.
// The coordinate order must put every parent before its children (the Model's order does: depth first).
#pragma once

#include <dmc/data.hpp>
#include <dmc/argument_checks.hpp>

#include <cmath>
#include <vector>

namespace dmc {

namespace detail {
/// f(j) for coordinate `from` and each of its ancestors, leaf to root (lambda: the coordinate parents).
/// The ancestors are walked as runs of consecutive coordinates (a limb's joints, the root's six): inside a
/// run the next coordinate is j - 1 and the test of lambda[j] is a predicted branch, so the walk does not
/// wait on a chain of dependent loads of lambda; only a run's end reads its parent to jump.
template <class F>
inline void forEachAncestorInclusive(const std::vector<int>& lambda, int from, F&& f) {
  for (int j = from; j >= 0;) {
    int t = j;
    for (;; --t) {
      f(t);
      if (t == 0 || lambda[t] != t - 1) break;  // the root coordinate ends every walk
    }
    j = lambda[t];
  }
}
}  // namespace detail

/// Factors M (symmetric, nv x nv; only the tree's entries are read) into H (nv x nv) along the tree whose
/// coordinate parents are `parentV` (Data::parentV). Returns false, leaving a factor that must not be used,
/// when a pivot is not positive and finite (M not positive definite).
inline bool treeFactor(const Model& m, const std::vector<int>& parentV, const Eigen::Ref<const MatX>& M, MatX& H) {
  DMC_CHECK_ARGUMENT_SIZE(M.rows(), m.nv, "treeFactor: M rows");
  DMC_CHECK_ARGUMENT_SIZE(M.cols(), m.nv, "treeFactor: M cols");
  DMC_CHECK_ARGUMENT_SIZE(H.rows(), m.nv, "treeFactor: H rows");
  DMC_CHECK_ARGUMENT_SIZE(H.cols(), m.nv, "treeFactor: H cols");
  DMC_CHECK_ARGUMENT_SIZE(static_cast<int>(parentV.size()), m.nv, "treeFactor: parentV");
  const std::vector<int>& lambda = parentV;
  for (int k = 0; k < m.nv; ++k) {  // copy the lower triangle along each coordinate's ancestors
    H(k, k) = M(k, k);
    if (lambda[k] >= 0) detail::forEachAncestorInclusive(lambda, lambda[k], [&](int i) { H(k, i) = M(k, i); });
  }
  for (int k = m.nv - 1; k >= 0; --k) {
    const double pivot = H(k, k);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    if (lambda[k] < 0) continue;
    const double inverse = 1.0 / pivot;  // one division per coordinate, not one per ancestor
    detail::forEachAncestorInclusive(lambda, lambda[k], [&](int i) {
      const double a = H(k, i) * inverse;
      detail::forEachAncestorInclusive(lambda, i, [&](int j) { H(i, j) -= a * H(k, j); });
      H(k, i) = a;
    });
  }
  return true;
}

/// Factors M (data.M after crba, plus whatever the caller added, e.g. rotor inertias on the diagonal)
/// into data.Mfactor.
inline bool treeFactor(const Model& m, Data& d, const Eigen::Ref<const MatX>& M) {
  return treeFactor(m, d.parentV, M, d.Mfactor);
}

/// x <- M^-1 x with the factor H of the last successful treeFactor on the tree `parentV`.
template <class Vec>
inline void treeSolveInPlace(const Model& m, const std::vector<int>& parentV, const MatX& H, Vec& x) {
  DMC_CHECK_ARGUMENT_SIZE(x.size(), m.nv, "treeSolveInPlace: x");
  const std::vector<int>& lambda = parentV;
  // L^T y = x: leaves first, each finished coordinate scattered onto its ancestors.
  for (int k = m.nv - 1; k >= 0; --k)
    if (lambda[k] >= 0) detail::forEachAncestorInclusive(lambda, lambda[k], [&](int i) { x[i] -= H(k, i) * x[k]; });
  for (int k = 0; k < m.nv; ++k) x[k] /= H(k, k);  // D z = y
  // L x = z: root first, each coordinate gathering from its ancestors.
  for (int k = 0; k < m.nv; ++k)
    if (lambda[k] >= 0) detail::forEachAncestorInclusive(lambda, lambda[k], [&](int i) { x[k] -= H(k, i) * x[i]; });
}

/// x <- M^-1 x with data.Mfactor.
template <class Vec>
inline void treeSolveInPlace(const Model& m, const Data& d, Vec& x) {
  treeSolveInPlace(m, d.parentV, d.Mfactor, x);
}

}  // namespace dmc
