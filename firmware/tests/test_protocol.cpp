// Frames: CRC, round trips, and every kind of bad frame rejected, counted and without effect.
#include <random>

#include "fw_test_support.hpp"

using namespace fwtest;

TEST(Protocol, CrcIsCcittFalse) {
  const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(dmc_fw_crc16(check, sizeof check), 0x29B1);  // the standard check value
}

TEST(Protocol, TableCrcEqualsTheBitwiseDefinitionOnEveryByteAndRandomFrames) {
  // The bitwise definition: poly 0x1021, init 0xFFFF, no reflection, no final xor.
  auto bitwise = [](const uint8_t* d, std::size_t n) {
    uint16_t crc = 0xFFFF;
    for (std::size_t i = 0; i < n; ++i) {
      crc = static_cast<uint16_t>(crc ^ (d[i] << 8));
      for (int b = 0; b < 8; ++b)
        crc = static_cast<uint16_t>(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
    }
    return crc;
  };
  for (int v = 0; v < 256; ++v) {  // every table entry is reached from the initial register
    const uint8_t one[2] = {static_cast<uint8_t>(v), static_cast<uint8_t>(255 - v)};
    ASSERT_EQ(dmc_fw_crc16(one, 2), bitwise(one, 2)) << v;
  }
  std::mt19937 rng(5);
  for (int k = 0; k < 2000; ++k) {
    uint8_t d[40];
    const std::size_t n = rng() % sizeof d;
    for (auto& x : d) x = static_cast<uint8_t>(rng());
    ASSERT_EQ(dmc_fw_crc16(d, n), bitwise(d, n)) << k;
  }
}

TEST(Protocol, CommandAndStateRoundTrip) {
  const dmc_fw_command c{0xBEEF, DMC_FW_MODE_CURRENT_TORQUE, 1, -123456789, 987654, -(5 << 16), 7 << 16, 3};
  uint8_t b[DMC_FW_COMMAND_FRAME_SIZE];
  ASSERT_EQ(dmc_fw_encode_command(&c, 9, b, sizeof b), sizeof b);
  dmc_fw_command d;
  uint8_t joint = 0;
  ASSERT_EQ(dmc_fw_decode_command(b, sizeof b, &d, &joint), DMC_FW_RX_OK);
  EXPECT_EQ(joint, 9);
  EXPECT_EQ(std::memcmp(&c, &d, sizeof c), 0);
  EXPECT_EQ(dmc_fw_encode_command(&c, 9, b, sizeof b - 1), 0u);  // too small a buffer

  const dmc_fw_state_frame s{3, 77, 2, DMC_FW_CONFIG_WATCHDOG_TICKS_MAX, 0x12, 0x34, 5, 0xDEADBEEF, -1,
                             INT32_MIN, INT32_MAX, 42};
  uint8_t sb[DMC_FW_STATE_FRAME_SIZE];
  ASSERT_EQ(dmc_fw_encode_state(&s, sb, sizeof sb), sizeof sb);
  dmc_fw_state_frame t;
  ASSERT_EQ(dmc_fw_decode_state(sb, sizeof sb, &t), DMC_FW_RX_OK);
  EXPECT_EQ(t.q_q24, -1);
  EXPECT_EQ(t.dq_q16, INT32_MIN);
  EXPECT_EQ(t.i_q16, INT32_MAX);
  EXPECT_EQ(t.tick, 0xDEADBEEFu);
  EXPECT_EQ(t.faults, 0x34);
  EXPECT_EQ(t.config_error, DMC_FW_CONFIG_WATCHDOG_TICKS_MAX);  // byte 7
  EXPECT_EQ(sb[7], DMC_FW_CONFIG_WATCHDOG_TICKS_MAX);
}

TEST(Protocol, EverySingleBitFlipIsRejected) {
  const auto good = commandFrame(5, DMC_FW_MODE_POSITION, 0.1, 0.0, 0.0, 100, 1);
  for (size_t byte = 0; byte < good.size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      auto f = good;
      f[byte] ^= static_cast<uint8_t>(1u << bit);
      dmc_fw_command c;
      uint8_t j;
      const auto r = dmc_fw_decode_command(f.data(), f.size(), &c, &j);
      EXPECT_TRUE(r == DMC_FW_RX_BAD_CRC || r == DMC_FW_RX_BAD_HEADER) << byte << ":" << bit;
    }
}

class Receive : public ::testing::Test {
 protected:
  dmc_fw_config cfg = makeConfig(hipPitch());
  dmc_fw_state st;
  void SetUp() override { dmc_fw_init(&st, &cfg, 0, 0); }
  dmc_fw_rx_result rx(const std::vector<uint8_t>& f) { return dmc_fw_receive(&st, &cfg, f.data(), f.size()); }
};

TEST_F(Receive, BadFramesAreCountedByReasonAndTheLastGoodCommandStays) {
  ASSERT_EQ(rx(commandFrame(10, DMC_FW_MODE_POSITION, 0.3, 0.1, 0, 200, 5)), DMC_FW_RX_OK);
  const dmc_fw_command kept = st.cmd;
  auto good = commandFrame(11, DMC_FW_MODE_CURRENT_TORQUE, -0.3, 0, 10, 10, 1);
  auto shortF = std::vector<uint8_t>(good.begin(), good.end() - 1);
  auto longF = good;
  longF.push_back(0);
  auto badMagic = good;
  badMagic[0] = 0x00;
  auto badCrc = good;
  badCrc[29] ^= 0xFF;
  EXPECT_EQ(rx(shortF), DMC_FW_RX_BAD_LENGTH);
  EXPECT_EQ(rx(longF), DMC_FW_RX_BAD_LENGTH);
  EXPECT_EQ(rx({}), DMC_FW_RX_BAD_LENGTH);
  EXPECT_EQ(dmc_fw_receive(&st, &cfg, nullptr, 30), DMC_FW_RX_BAD_LENGTH);
  EXPECT_EQ(rx(badMagic), DMC_FW_RX_BAD_HEADER);
  EXPECT_EQ(rx(badCrc), DMC_FW_RX_BAD_CRC);
  EXPECT_EQ(rx(commandFrame(12, DMC_FW_MODE_POSITION, 0, 0, 0, 1, 1, /*joint*/ 4)), DMC_FW_RX_WRONG_JOINT);
  EXPECT_EQ(rx(commandFrame(10, DMC_FW_MODE_POSITION, 0, 0, 0, 1, 1)), DMC_FW_RX_STALE);  // replay
  EXPECT_EQ(rx(commandFrame(9, DMC_FW_MODE_POSITION, 0, 0, 0, 1, 1)), DMC_FW_RX_STALE);   // older
  EXPECT_EQ(rx(commandFrame(13, 7, 0, 0, 0, 1, 1)), DMC_FW_RX_OUT_OF_RANGE);              // no such mode
  EXPECT_EQ(rx(commandFrame(14, DMC_FW_MODE_POSITION, 0, 0, 0, -1, 1)), DMC_FW_RX_OUT_OF_RANGE);
  EXPECT_EQ(rx(commandFrame(15, DMC_FW_MODE_POSITION, 5.0, 0, 0, 1, 1)), DMC_FW_RX_OUT_OF_RANGE);  // far off
  EXPECT_EQ(std::memcmp(&st.cmd, &kept, sizeof kept), 0);
  EXPECT_EQ(st.rx.accepted, 1);
  EXPECT_EQ(st.rx.bad_length, 4);
  EXPECT_EQ(st.rx.bad_header, 1);
  EXPECT_EQ(st.rx.bad_crc, 1);
  EXPECT_EQ(st.rx.wrong_joint, 1);
  EXPECT_EQ(st.rx.stale, 2);
  EXPECT_EQ(st.rx.out_of_range, 3);
  uint8_t sb[DMC_FW_STATE_FRAME_SIZE];
  ASSERT_EQ(dmc_fw_write_state(&st, &cfg, sb, sizeof sb), sizeof sb);
  dmc_fw_state_frame s;
  ASSERT_EQ(dmc_fw_decode_state(sb, sizeof sb, &s), DMC_FW_RX_OK);
  EXPECT_EQ(s.rejected, 12);
  EXPECT_EQ(s.seq, 10);
}

TEST_F(Receive, SequenceNumbersWrapAround) {
  ASSERT_EQ(rx(commandFrame(0xFFFE, DMC_FW_MODE_DAMP, 0, 0, 0, 0, 0)), DMC_FW_RX_OK);
  EXPECT_EQ(rx(commandFrame(0xFFFF, DMC_FW_MODE_DAMP, 0, 0, 0, 0, 0)), DMC_FW_RX_OK);
  EXPECT_EQ(rx(commandFrame(0x0000, DMC_FW_MODE_DAMP, 0, 0, 0, 0, 0)), DMC_FW_RX_OK);
  EXPECT_EQ(rx(commandFrame(0xFFFF, DMC_FW_MODE_DAMP, 0, 0, 0, 0, 0)), DMC_FW_RX_STALE);
}

TEST_F(Receive, ReferencesBeyondTheJointAreClampedAndReported) {
  ASSERT_EQ(rx(commandFrame(1, DMC_FW_MODE_CURRENT_TORQUE, 0.9, 99.0, 9999.0, 1e4, 1e4)), DMC_FW_RX_OK);
  EXPECT_EQ(st.cmd.q_ref_q24, cfg.q_max_q24);
  EXPECT_EQ(st.cmd.dq_ref_q16, cfg.dq_max_q16);
  EXPECT_EQ(st.cmd.tau_ref_q16, cfg.torque_max_q16);
  EXPECT_EQ(st.cmd.kp_q16, cfg.kp_max_q16);
  EXPECT_EQ(st.cmd.kd_q16, cfg.kd_max_q16);
  EXPECT_EQ(st.cmd_limits, DMC_FW_LIMIT_POSITION | DMC_FW_LIMIT_VELOCITY | DMC_FW_LIMIT_TORQUE | DMC_FW_LIMIT_GAIN);
}
