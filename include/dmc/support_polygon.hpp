// The support region on the horizontal plane: the convex hull of the corners of every contact rectangle in
// contact, projected along z, and the projection of a point onto it. Fixed capacity, no heap.
#pragma once

#include "spatial.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace dmc {

template <int MaxPoints = 64>
class SupportPolygon {
 public:
  void clear() { n_ = hull_ = 0; }

  /// Adds the four corners of a rectangle (full sides sx, sy in the x-y plane of `frame`). Returns false
  /// when the capacity is full or a value is not finite (the rectangle is then ignored: a NaN corner would
  /// leave the hull's sort undefined).
  bool addRectangle(const SE3& frame, double sx, double sy) {
    if (n_ + 4 > MaxPoints || !frame.p.allFinite() || !frame.R.allFinite() || !std::isfinite(sx) || !std::isfinite(sy))
      return false;
    for (int i = 0; i < 4; ++i) {
      const Vec3 c = frame.act(Vec3((i & 1 ? 0.5 : -0.5) * sx, (i & 2 ? 0.5 : -0.5) * sy, 0.0));
      pts_[n_++] = {c.x(), c.y()};
    }
    hull_ = -1;
    return true;
  }
  bool addPoint(double x, double y) {
    if (n_ + 1 > MaxPoints || !std::isfinite(x) || !std::isfinite(y)) return false;
    pts_[n_++] = {x, y};
    hull_ = -1;
    return true;
  }

  bool empty() const { return n_ == 0; }
  /// Hull vertices, counter-clockwise (valid after contains()/project()/hull()).
  int hull() {
    build();
    return hull_;
  }
  const std::array<double, 2>& vertex(int i) const { return h_[i]; }

  /// Whether (x, y) is inside (a non-finite point is not).
  bool contains(double x, double y) {
    build();
    if (hull_ < 3 || !std::isfinite(x) || !std::isfinite(y)) return false;
    for (int i = 0; i < hull_; ++i) {
      const auto& a = h_[i];
      const auto& b = h_[(i + 1) % hull_];
      if (cross(a, b, {x, y}) < -1e-12) return false;
    }
    return true;
  }

  /// The nearest point of the region to (x, y), shrunk inwards by `margin` (m) where the region allows;
  /// returns false (point unchanged) if there is no region or the point is not finite.
  bool project(double& x, double& y, double margin = 0.0) {
    build();
    if (hull_ == 0 || !std::isfinite(x) || !std::isfinite(y)) return false;
    if (contains(x, y) && distanceToBoundary(x, y) >= margin) return true;
    // The nearest boundary point, then pulled towards the centroid by the margin (bounded by the centroid).
    double bx = h_[0][0], by = h_[0][1], best = INFINITY;
    for (int i = 0; i < std::max(1, hull_); ++i) {
      const auto& a = h_[i];
      const auto& b = h_[(i + 1) % hull_];
      const double ex = b[0] - a[0], ey = b[1] - a[1], L2 = ex * ex + ey * ey;
      double t = L2 > 0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / L2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double px = a[0] + t * ex, py = a[1] + t * ey, d = (px - x) * (px - x) + (py - y) * (py - y);
      if (d < best) { best = d; bx = px; by = py; }
    }
    double cx = 0, cy = 0;
    for (int i = 0; i < hull_; ++i) { cx += h_[i][0]; cy += h_[i][1]; }
    cx /= hull_;
    cy /= hull_;
    const double dx = cx - bx, dy = cy - by, dc = std::sqrt(dx * dx + dy * dy);
    const double s = dc > 0 ? std::min(margin, dc) / dc : 0.0;
    x = bx + s * dx;
    y = by + s * dy;
    return true;
  }

  /// Distance from an inside point to the boundary (0 outside).
  double distanceToBoundary(double x, double y) {
    build();
    if (!contains(x, y)) return 0.0;
    double d = INFINITY;
    for (int i = 0; i < hull_; ++i) {
      const auto& a = h_[i];
      const auto& b = h_[(i + 1) % hull_];
      const double L = std::hypot(b[0] - a[0], b[1] - a[1]);
      if (L > 0) d = std::min(d, cross(a, b, {x, y}) / L);
    }
    return d;
  }

 private:
  using P = std::array<double, 2>;
  static double cross(const P& o, const P& a, const P& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  }
  /// Andrew's monotone chain on a sorted copy.
  void build() {
    if (hull_ >= 0) return;
    std::array<P, MaxPoints> s;  // the n_ points only: the capacity may be far larger than the contacts
    std::copy_n(pts_.begin(), n_, s.begin());
    for (int i = 1; i < n_; ++i)  // insertion sort: at most MaxPoints points, no library threshold games
      for (int j = i; j > 0 && s[j] < s[j - 1]; --j) std::swap(s[j], s[j - 1]);
    int k = 0;
    if (n_ < 3) {
      for (int i = 0; i < n_; ++i) h_[k++] = s[i];
      hull_ = k;
      return;
    }
    std::array<P, 2 * MaxPoints> w;
    for (int i = 0; i < n_; ++i) {
      while (k >= 2 && cross(w[k - 2], w[k - 1], s[i]) <= 0) --k;
      w[k++] = s[i];
    }
    for (int i = n_ - 2, lo = k + 1; i >= 0; --i) {
      while (k >= lo && cross(w[k - 2], w[k - 1], s[i]) <= 0) --k;
      w[k++] = s[i];
    }
    hull_ = k - 1;
    for (int i = 0; i < hull_; ++i) h_[i] = w[i];
  }

  std::array<P, MaxPoints> pts_{};
  std::array<P, MaxPoints> h_{};
  int n_ = 0, hull_ = 0;
};

}  // namespace dmc
