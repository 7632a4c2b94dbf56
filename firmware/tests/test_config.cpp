// Physical -> fixed-point configuration: values within quantization, every bad field named.
#include "fw_test_support.hpp"

using namespace fwtest;

TEST(Config, DefaultsConvertAndRoundTripWithinQuantization) {
  const dmc_fw_physical_config p = hipPitch();
  const dmc_fw_config c = makeConfig(p);
  EXPECT_EQ(dmc_fw_config_check(&c), 0);
  EXPECT_NEAR(q16(c.inv_kt_r_q16), 1.0 / (0.0205 * 240), 1.0 / 65536);
  EXPECT_NEAR(q16(c.kt_r_q16), 0.0205 * 240, 1.0 / 65536);
  EXPECT_NEAR(dmc_fw_from_q(c.rad_per_count_q48, 48), 2 * M_PI / (4096 * 240), 1e-14);
  EXPECT_NEAR(q24(c.q_min_q24), -2.4, 1e-7);
  EXPECT_NEAR(q16(c.current_max_q16), 100.0, 1e-4);
  EXPECT_NEAR(q16(c.pi_kp_q16), 5e-5 * 2 * M_PI * 2000, 1e-4);
  EXPECT_EQ(c.tick_rate_hz, 40000);
  EXPECT_EQ(c.extrapolation_ticks, 80u);
  EXPECT_EQ(c.watchdog_ticks, 800u);
}

TEST(Config, EveryUnrepresentableOrInconsistentValueIsAnErrorNamingTheField) {
  struct Case { const char* field; std::function<void(dmc_fw_physical_config&)> edit; };
  const std::vector<Case> cases = {
      {"current_continuous", [](auto& p) { p.current_continuous = p.current_max * 2; }},
      {"current_trip", [](auto& p) { p.current_trip = p.current_max / 2; }},
      {"q_min", [](auto& p) { p.q_min = 1.0; p.q_max = 0.5; }},
      {"q_max", [](auto& p) { p.q_max = 500.0; }},          // beyond Q8.24
      {"torque_max", [](auto& p) { p.torque_max = NAN; }},
      {"resistance", [](auto& p) { p.resistance = -1.0; }},
      {"gear_ratio", [](auto& p) { p.gear_ratio = 0.0; }},
      {"current_bandwidth_hz", [](auto& p) { p.current_bandwidth_hz = 10000.0; }},
      {"tick_rate_hz", [](auto& p) { p.tick_rate_hz = 10.0; }},
      {"duty_max", [](auto& p) { p.duty_max = 1.5; }},
      {"vbus_max", [](auto& p) { p.vbus_max = 400.0; }},
      {"watchdog_s", [](auto& p) { p.watchdog_s = -1.0; }},
      {"joint_id", [](auto& p) { p.joint_id = 300; }},
      {"encoder_max_speed", [](auto& p) { p.encoder_max_speed = 1e6; }},
      {"adc_amp_per_count", [](auto& p) { p.adc_amp_per_count = 1e6; }},
      {"i2t_limit", [](auto& p) { p.i2t_trip = p.i2t_limit / 2; }},
      {"friction_comp_coulomb", [](auto& p) { p.friction_comp_coulomb = -1.0; }},
      {"friction_comp_band", [](auto& p) { p.friction_comp_coulomb = 5.0; p.friction_comp_max = 10.0; p.friction_comp_band = 0.0; }},
      {"friction_comp_max", [](auto& p) { p.friction_comp_max = 2 * p.torque_max; }},  // beyond the current limit
      {"friction_comp_max", [](auto& p) { p.friction_comp_coulomb = 2.0; p.friction_comp_max = 0.0; }},  // on, but bounded to 0
  };
  for (const auto& k : cases) {
    dmc_fw_physical_config p = hipPitch();
    k.edit(p);
    dmc_fw_config c;
    char err[256] = {0};
    EXPECT_EQ(dmc_fw_config_from_physical(&p, &c, err, sizeof err), -1) << k.field;
    EXPECT_NE(std::string(err).find(k.field), std::string::npos) << "'" << k.field << "' not in: " << err;
  }
}

TEST(Config, TheTargetCheckRejectsACorruptedConfiguration) {
  dmc_fw_config c = makeConfig(hipPitch());
  c.magic ^= 1;
  EXPECT_NE(dmc_fw_config_check(&c), 0);
  dmc_fw_state s;
  dmc_fw_init(&s, &c, 0, 0);
  EXPECT_TRUE(s.faults & DMC_FW_FAULT_CONFIG);
  dmc_fw_inputs in{2048, 3277, 0};
  dmc_fw_outputs out;
  dmc_fw_tick(&s, &c, &in, &out);
  EXPECT_EQ(out.mode, DMC_FW_MODE_BRAKE);
  EXPECT_EQ(out.duty_q15, 0);
  dmc_fw_clear_faults(&s);
  EXPECT_TRUE(s.faults & DMC_FW_FAULT_CONFIG);  // not clearable
}
