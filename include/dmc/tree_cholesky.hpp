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

namespace dmc {

/// Factors M (symmetric, nv x nv; only the tree's entries of its lower triangle are read) into H (nv x nv)
/// along the tree whose coordinates' ancestors are `paths` (Data::ancestorsV). H holds L transposed,
/// H(i, k) = L(k, i) for each ancestor i of k, and D(k) at H(k, k): every update reads and writes along a
/// column of H (contiguous in Eigen's column-major storage; a row's entries are 8 nv bytes apart).
/// Returns false, leaving a factor that must not be used, when a pivot is not positive and finite (M not
/// positive definite).
inline bool treeFactor(const Model& m, const CoordinatePaths& paths, const Eigen::Ref<const MatX>& M, MatX& H) {
  DMC_CHECK_ARGUMENT_SIZE(M.rows(), m.nv, "treeFactor: M rows");
  DMC_CHECK_ARGUMENT_SIZE(M.cols(), m.nv, "treeFactor: M cols");
  DMC_CHECK_ARGUMENT_SIZE(H.rows(), m.nv, "treeFactor: H rows");
  DMC_CHECK_ARGUMENT_SIZE(H.cols(), m.nv, "treeFactor: H cols");
  DMC_CHECK_ARGUMENT_SIZE(static_cast<int>(paths.start.size()), m.nv + 1, "treeFactor: paths");
  for (int k = 0; k < m.nv; ++k) {  // the lower triangle along each coordinate's ancestors, transposed
    H(k, k) = M(k, k);
    const int* P = paths.begin(k);
    for (int t = 0, d = paths.size(k); t < d; ++t) H(P[t], k) = M(k, P[t]);
  }
  for (int k = m.nv - 1; k >= 0; --k) {
    const double pivot = H(k, k);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    const double inverse = 1.0 / pivot;  // one division per coordinate, not one per ancestor
    const int* P = paths.begin(k);
    const int d = paths.size(k);
    double* hk = &H(0, k);
    for (int p = 0; p < d; ++p) {  // k's ancestors leaf to root: i's own ancestors are P[p + 1 ..]
      const int i = P[p];
      const double a = hk[i] * inverse;
      double* hi = &H(0, i);
      hi[i] -= a * hk[i];  // row i of the trailing matrix loses a times row k, along i and its ancestors
      for (int t = p + 1; t < d; ++t) hi[P[t]] -= a * hk[P[t]];
      hk[i] = a;
    }
  }
  return true;
}

/// Factors M (data.M after crba, plus whatever the caller added, e.g. rotor inertias on the diagonal)
/// into data.Mfactor.
inline bool treeFactor(const Model& m, Data& d, const Eigen::Ref<const MatX>& M) {
  return treeFactor(m, d.ancestorsV, M, d.Mfactor);
}

/// x <- M^-1 x with the factor H of the last successful treeFactor on the tree of `paths`.
template <class Vec>
inline void treeSolveInPlace(const Model& m, const CoordinatePaths& paths, const MatX& H, Vec& x) {
  DMC_CHECK_ARGUMENT_SIZE(x.size(), m.nv, "treeSolveInPlace: x");
  DMC_CHECK_ARGUMENT_SIZE(static_cast<int>(paths.start.size()), m.nv + 1, "treeSolveInPlace: paths");
  // L^T y = x: leaves first, each finished coordinate scattered onto its ancestors (a column of H each).
  for (int k = m.nv - 1; k >= 0; --k) {
    const double xk = x[k];
    const int* P = paths.begin(k);
    for (int t = 0, d = paths.size(k); t < d; ++t) x[P[t]] -= H(P[t], k) * xk;
  }
  for (int k = 0; k < m.nv; ++k) x[k] /= H(k, k);  // D z = y
  // L x = z: root first, each coordinate gathering from its ancestors (leaf to root, in one sum's order).
  for (int k = 0; k < m.nv; ++k) {
    const int* P = paths.begin(k);
    for (int t = 0, d = paths.size(k); t < d; ++t) x[k] -= H(P[t], k) * x[P[t]];
  }
}

/// x <- M^-1 x with data.Mfactor.
template <class Vec>
inline void treeSolveInPlace(const Model& m, const Data& d, Vec& x) {
  treeSolveInPlace(m, d.ancestorsV, d.Mfactor, x);
}

}  // namespace dmc
