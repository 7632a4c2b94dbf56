// Fixed-point primitives against exact integer references.
#include "fw_test_support.hpp"

namespace {
__extension__ typedef __int128 i128;  // exact reference arithmetic
i128 floorDiv(i128 x, unsigned n) {  // exact floor(x / 2^n)
  const i128 d = static_cast<i128>(1) << n;
  i128 q = x / d;
  if (x % d != 0 && x < 0) --q;
  return q;
}
}  // namespace

TEST(Fixed, FloorAndRoundShiftAreExactForEveryInputSign) {
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int64_t> u(INT64_MIN / 4, INT64_MAX / 4);
  for (int k = 0; k < 200000; ++k) {
    const int64_t x = k < 8 ? std::vector<int64_t>{0, 1, -1, 2, -2, INT64_MIN / 4, INT64_MAX / 4, -3}[k] : u(rng);
    const unsigned n = 1 + static_cast<unsigned>(k % 40);
    ASSERT_EQ(dmc_fw_floor_shift(x, n), static_cast<int64_t>(floorDiv(x, n))) << x << " >> " << n;
    // Round to nearest, ties toward +infinity.
    const i128 r = floorDiv(static_cast<i128>(x) + (static_cast<i128>(1) << (n - 1)), n);
    ASSERT_EQ(dmc_fw_round_shift(x, n), static_cast<int64_t>(r));
  }
  EXPECT_EQ(dmc_fw_round_shift(-3, 1), -1);  // -1.5 -> -1 (tie toward +inf)
  EXPECT_EQ(dmc_fw_round_shift(3, 1), 2);    //  1.5 ->  2
  EXPECT_EQ(dmc_fw_floor_shift(INT64_MIN, 62), -2);
}

TEST(Fixed, SaturationNeverWrapsAndReportsItself) {
  bool sat = false;
  EXPECT_EQ(dmc_fw_sat32(static_cast<int64_t>(INT32_MAX) + 1, &sat), INT32_MAX);
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(dmc_fw_sat32(static_cast<int64_t>(INT32_MIN) - 5, &sat), INT32_MIN);
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(dmc_fw_add(INT32_MAX, 1, &sat), INT32_MAX);
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(dmc_fw_mul(1 << 20, 1 << 20, 16, &sat), 1 << 24);
  EXPECT_FALSE(sat);
  EXPECT_EQ(dmc_fw_mul(INT32_MAX, INT32_MAX, 16, &sat), INT32_MAX);
  EXPECT_TRUE(sat);
  EXPECT_EQ(dmc_fw_abs32(INT32_MIN), INT32_MAX);
  bool hit = false;
  EXPECT_EQ(dmc_fw_clamp(5, -3, 3, &hit), 3);
  EXPECT_TRUE(hit);
}

TEST(Fixed, MultiplyMatchesTheRealProductWithinHalfAnLsb) {
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<int32_t> u(-(1 << 24), 1 << 24);
  for (int k = 0; k < 100000; ++k) {
    const int32_t a = u(rng), b = u(rng);
    bool sat = false;
    const double exact = static_cast<double>(a) * static_cast<double>(b) / 65536.0;
    const int32_t got = dmc_fw_mul(a, b, 16, &sat);
    if (!sat) {
      ASSERT_LE(std::abs(got - exact), 0.5 + 1e-9);
    }
  }
}
