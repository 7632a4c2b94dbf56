// The log's fast "%.9g" (sim/number_format.hpp) against snprintf, the reference it replaces.
#include "number_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

namespace {

std::string printfG9(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string fastG9(double v) {
  char buf[64];
  return std::string(buf, dmc::sim::formatG9(buf, buf + sizeof buf, v));
}

TEST(NumberFormat, MatchesPrintfOnMillionsOfValues) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-17.0, 33.0), mantissa(1.0, 10.0);  // the fast path's range and beyond
  std::uniform_int_distribution<int> sign(0, 1);
  long mismatches = 0;
  for (int i = 0; i < 2000000 && mismatches < 5; ++i) {
    const double v = (sign(rng) ? -1.0 : 1.0) * std::pow(10.0, exponent(rng));
    if (fastG9(v) != printfG9(v)) {
      ++mismatches;
      ADD_FAILURE() << "v = " << printfG9(v) << " (" << std::hexfloat << v << "): fast " << fastG9(v);
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(NumberFormat, MatchesPrintfAtTheEdges) {
  // Powers of ten and their neighbours, the values that round up to the next power, %g's switch to
  // exponential notation at 1e-4 and 1e9, the fast path's ends at 1e-14 and 1e31, ties of the ninth digit,
  // zero, signed zero and non-finite values.
  std::vector<double> values = {0.0, -0.0, 1.0, -1.0, 0.5, 123456789.0, 999999999.0, 999999999.5, 999999999.4,
                                9.999999995, 9.9999999949, 0.00099999999951, 0.0001, 9.99999999e-5,
                                9.999999995e-5, 1.25, 0.000125, 1e9, 1e-5, 1e300, -1e-300, 1.5e-5, -2e10, 9.9999999996e30,
                                1e31, 1e-14, 9.99999999e-15, 1.00000000e-14, 123456789e20,
                                std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min()};
  for (int e = -16; e <= 32; ++e) {
    const double p = std::pow(10.0, e);
    for (double x : {p, std::nextafter(p, 0.0), std::nextafter(p, 1e300), p * (1 - 5e-10), p * (1 + 5e-10)})
      values.push_back(x);
  }
  for (int n = -20000; n <= 20000; ++n)  // short decimals: the trailing zeros %g drops
    for (double scale : {1e-9, 1e-4, 1e-3, 0.5, 1.0, 1e3, 1e9}) values.push_back(n * scale);
  for (double v : values) EXPECT_EQ(fastG9(v), printfG9(v)) << std::hexfloat << v;
}

TEST(NumberFormat, LoggedQuantitiesTakeTheFastPath) {
  // What the fast path covers, so that the log's cost is the fast path's: a value in [1e-14, 1e31) that is
  // not a near-tie, in fixed or exponential notation.
  int x = 0;
  std::int64_t digits = 0;
  EXPECT_TRUE(dmc::sim::detail::nineDigits(0.702704936, x, digits));
  EXPECT_EQ(x, -1);
  EXPECT_EQ(digits, 702704936);
  EXPECT_TRUE(dmc::sim::detail::nineDigits(1497.04593, x, digits));
  EXPECT_EQ(x, 3);
  EXPECT_TRUE(dmc::sim::detail::nineDigits(3.14159265e-7, x, digits));  // a residue at rest
  EXPECT_EQ(x, -7);
  EXPECT_EQ(digits, 314159265);
  EXPECT_TRUE(dmc::sim::detail::nineDigits(2.5e12, x, digits));
  EXPECT_EQ(x, 12);
  EXPECT_FALSE(dmc::sim::detail::nineDigits(1e-15, x, digits));
  EXPECT_FALSE(dmc::sim::detail::nineDigits(1e31, x, digits));
  EXPECT_FALSE(dmc::sim::detail::nineDigits(0.0, x, digits));
}

}  // namespace
