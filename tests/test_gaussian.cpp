// The co-simulation's normal generator (sim/gaussian.hpp) against the standard normal distribution: its
// moments, its CDF (Kolmogorov-Smirnov over a million samples), the tail beyond the ziggurat's base strip
// (where a table or fallback error would show), independence of successive samples, and determinism.
#include "gaussian.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using dmc::sim::Gaussian;

namespace {
double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
}  // namespace

TEST(Gaussian, SamplesAreStandardNormal) {
  Gaussian g(42);
  const int n = 1000000;
  std::vector<double> x(n);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0, lag = 0;
  for (int i = 0; i < n; ++i) {
    x[i] = g();
    m1 += x[i];
    m2 += x[i] * x[i];
    m3 += x[i] * x[i] * x[i];
    m4 += x[i] * x[i] * x[i] * x[i];
    if (i) lag += x[i] * x[i - 1];
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n, lag /= n - 1;
  // Standard errors at n = 1e6: 1e-3 (mean), 1.4e-3 (variance), 2.4e-3 (skew), 5e-3 (kurtosis); 5 sigma.
  EXPECT_NEAR(m1, 0.0, 5e-3);
  EXPECT_NEAR(m2, 1.0, 7e-3);
  EXPECT_NEAR(m3, 0.0, 1.2e-2);
  EXPECT_NEAR(m4, 3.0, 2.5e-2);
  EXPECT_NEAR(lag, 0.0, 5e-3);
  std::sort(x.begin(), x.end());
  double ks = 0;
  for (int i = 0; i < n; ++i) ks = std::max(ks, std::max(std::abs(phi(x[i]) - double(i) / n), std::abs(phi(x[i]) - double(i + 1) / n)));
  EXPECT_LT(ks * std::sqrt(double(n)), 1.95);  // Kolmogorov's 0.1 % critical value
  // Beyond the base strip (|x| > 3.4426): 5.76e-4 of the mass, 576 expected, sd 24.
  const long tail = std::count_if(x.begin(), x.end(), [](double v) { return std::abs(v) > 3.442619855899; });
  EXPECT_NEAR(double(tail), 2.0 * (1.0 - phi(3.442619855899)) * n, 5 * 24.0);
  // Beyond 4.5 sigma: 6.8 expected; the ziggurat's tail reaches there.
  EXPECT_GT(x.front(), -7.0);
  EXPECT_LT(x.back(), 7.0);
  EXPECT_LT(x.front(), -4.0);
  EXPECT_GT(x.back(), 4.0);
}

TEST(Gaussian, TheSameSeedGivesTheSameSamplesAndAnotherSeedOthers) {
  Gaussian a(7), b(7), c(8);
  int same = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a(), y = b(), z = c();
    EXPECT_EQ(x, y);
    same += x == z;
  }
  EXPECT_EQ(same, 0);
}
