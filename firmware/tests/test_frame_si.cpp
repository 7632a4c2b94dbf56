// frame_si.h: the SI view of every fixed-point frame field agrees with dmc_fw_to_q, the host's conversion
// the other way: exact for values the format represents, within one LSB for any other value in range.
#include <limits>

#include "fw_test_support.hpp"

using namespace fwtest;

namespace {
struct Format {
  const char* name;
  int frac;
  double range;  // |value| the field holds (the int32 or int16 range of the format)
  double (*to_si)(int32_t);
};
double duty(int32_t v) { return dmc_fw_duty_to_si(static_cast<int16_t>(v)); }
const Format kFormats[] = {
    {"Q8.24 (angle)", 24, 128.0, dmc_fw_q24_to_si},
    {"Q16.16 (rate, current, torque, voltage)", 16, 32768.0, dmc_fw_q16_to_si},
    {"Q1.15 (duty)", 15, 1.0, duty},
};
}  // namespace

TEST(FrameSi, EveryFormatRoundTripsWithToQ) {
  std::mt19937_64 rng(11);
  for (const Format& f : kFormats) {
    const double lsb = std::ldexp(1.0, -f.frac);
    std::uniform_real_distribution<double> value(-f.range, f.range - lsb);
    const int64_t lo = -(int64_t{1} << (f.frac + static_cast<int>(std::log2(f.range))));
    const int64_t hi = -lo - 1;
    std::uniform_int_distribution<int64_t> word(lo, hi);
    for (int k = 0; k < 20000; ++k) {
      const double v = value(rng);  // any value in range: to the nearest word and back, within half an LSB
      int32_t q = 0;
      ASSERT_EQ(dmc_fw_to_q(v, f.frac, &q), 0) << f.name << " " << v;
      EXPECT_LE(std::abs(f.to_si(q) - v), 0.5 * lsb) << f.name << " " << v;
      const auto w = static_cast<int32_t>(word(rng));  // a representable value: exact both ways
      const double exact = std::ldexp(static_cast<double>(w), -f.frac);
      EXPECT_EQ(f.to_si(w), exact) << f.name << " " << w;
      ASSERT_EQ(dmc_fw_to_q(exact, f.frac, &q), 0);
      EXPECT_EQ(q, w) << f.name;
    }
    for (const int64_t w : {lo, hi, int64_t{0}, int64_t{1}, int64_t{-1}}) {  // the ends of the format
      const auto w32 = static_cast<int32_t>(w);
      int32_t q = 0;
      ASSERT_EQ(dmc_fw_to_q(f.to_si(w32), f.frac, &q), 0) << f.name << " " << w;
      EXPECT_EQ(q, w32) << f.name;
    }
  }
}

TEST(FrameSi, TheStateViewReadsEachFieldInItsFormat) {
  dmc_fw_state_frame st{};
  st.q_q24 = toQ(-2.25, 24);
  st.dq_q16 = toQ(3.5, 16);
  st.i_q16 = std::numeric_limits<int32_t>::min();
  st.tau_q16 = std::numeric_limits<int32_t>::max();
  uint8_t b[DMC_FW_STATE_FRAME_SIZE];
  ASSERT_EQ(dmc_fw_encode_state(&st, b, sizeof b), sizeof b);
  dmc_fw_state_frame back;
  ASSERT_EQ(dmc_fw_decode_state(b, sizeof b, &back), DMC_FW_RX_OK);
  const dmc_fw_state_si si = dmc_fw_state_to_si(&back);
  EXPECT_EQ(si.q, -2.25);
  EXPECT_EQ(si.dq, 3.5);
  EXPECT_EQ(si.current, -32768.0);
  EXPECT_EQ(si.tau, 32768.0 - std::ldexp(1.0, -16));
}
