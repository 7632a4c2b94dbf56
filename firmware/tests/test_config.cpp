// Physical -> fixed-point configuration: values within quantization, every bad field named.
#include "fw_test_support.hpp"

#include <set>

using namespace fwtest;

TEST(Config, DefaultsConvertAndRoundTripWithinQuantization) {
  const dmc_fw_physical_config p = hipPitch();
  const dmc_fw_config c = makeConfig(p);
  EXPECT_EQ(dmc_fw_config_check(&c), DMC_FW_CONFIG_OK);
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
      {"watchdog_s", [](auto& p) { p.watchdog_s = 60000.0; }},  // 2.4e9 ticks: past the 2^31 the counter holds
      {"frame_rate_hz", [](auto& p) { p.frame_rate_hz = 1e-6; }},  // 4e10 ticks per frame: beyond uint32
      // 2^32 + 80 ticks per frame: a conversion before the range check wraps it to 80 (x86-64) and passes.
      {"frame_rate_hz", [](auto& p) { p.frame_rate_hz = p.tick_rate_hz / (4294967296.0 + 80.0); }},
      {"joint_id", [](auto& p) { p.joint_id = 300; }},
      {"encoder_max_speed", [](auto& p) { p.encoder_max_speed = 1e6; }},
      {"adc_amp_per_count", [](auto& p) { p.adc_amp_per_count = 1e6; }},
      {"adc_offset_tolerance_counts", [](auto& p) { p.adc_offset_tolerance_counts = 2000.0; }},  // 117 A > the 110 A trip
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
  EXPECT_EQ(dmc_fw_config_check(&c), DMC_FW_CONFIG_MAGIC_MISMATCH);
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

namespace {
/// dmc_fw_init with `c` latches CONFIG (unless `code` is OK), and the state frame reports `code` (byte 7):
/// a board can say which check failed.
void expectInitReports(const dmc_fw_config& c, dmc_fw_config_error code, const char* name) {
  dmc_fw_state s;
  dmc_fw_init(&s, &c, 0, 0);
  EXPECT_EQ(s.faults, code == DMC_FW_CONFIG_OK ? 0 : DMC_FW_FAULT_CONFIG) << name;
  uint8_t frame[DMC_FW_STATE_FRAME_SIZE];
  dmc_fw_state_frame st;
  ASSERT_EQ(dmc_fw_write_state(&s, &c, frame, sizeof frame), sizeof frame);
  ASSERT_EQ(dmc_fw_decode_state(frame, sizeof frame, &st), DMC_FW_RX_OK);
  EXPECT_EQ(st.config_error, code) << name;
  EXPECT_EQ(st.faults, s.faults) << name;
}
}  // namespace

// Every dmc_fw_config_error code: a valid configuration edited so that exactly that check fails (where a
// field bounds another, the other is moved out of the way), the code returned, and its name and
// description on the host. A code added without a case here fails the coverage check at the end.
TEST(Config, EachConfigErrorCodeIsReturnedForItsOwnViolationAndNamed) {
#define CODE(x) DMC_FW_CONFIG_##x, "DMC_FW_CONFIG_" #x
  struct Case {
    dmc_fw_config_error code;
    const char* name;
    std::function<void(dmc_fw_config&)> edit;
  };
  const std::vector<Case> cases = {
      {CODE(MAGIC_MISMATCH), [](auto& c) { c.magic ^= 1; }},
      {CODE(TICK_RATE), [](auto& c) { c.tick_rate_hz = 0; }},
      {CODE(ADC_MAX), [](auto& c) { c.adc_max = 0; }},
      {CODE(ADC_CALIBRATION_TICKS), [](auto& c) { c.adc_calibration_ticks = 65536; }},
      {CODE(RAD_PER_COUNT), [](auto& c) { c.rad_per_count_q48 = 0; }},
      {CODE(VEL_PER_COUNT), [](auto& c) { c.vel_per_count_q32 = -1; }},
      {CODE(ENCODER_MAX_STEP), [](auto& c) { c.encoder_max_step = 16384; }},
      {CODE(AMP_PER_COUNT), [](auto& c) { c.amp_per_count_q24 = 1 << 22; }},
      {CODE(VOLT_PER_COUNT), [](auto& c) { c.volt_per_count_q24 = 0; }},
      {CODE(VEL_ALPHA), [](auto& c) { c.vel_alpha_q30 = DMC_FW_ONE_Q30 + 1; }},
      {CODE(INV_KT_R), [](auto& c) { c.inv_kt_r_q16 = 0; }},
      {CODE(KT_R), [](auto& c) { c.kt_r_q16 = 0; }},
      {CODE(KE_R), [](auto& c) { c.ke_r_q16 = -1; }},
      {CODE(RESISTANCE), [](auto& c) { c.resistance_q16 = -1; }},
      {CODE(PI_KP), [](auto& c) { c.pi_kp_q16 = -1; }},
      {CODE(PI_KI), [](auto& c) { c.pi_ki_q16 = -1; }},
      {CODE(DUTY_MAX), [](auto& c) { c.duty_max_q15 = 32768; }},
      {CODE(CURRENT_MAX), [](auto& c) { c.current_max_q16 = 8000 * 65536 + 1; c.current_trip_q16 = INT32_MAX; }},
      {CODE(CURRENT_CONTINUOUS), [](auto& c) { c.current_continuous_q16 = 0; c.i2_continuous_q16 = 0; }},
      {CODE(CURRENT_TRIP), [](auto& c) { c.current_trip_q16 = c.current_max_q16 - 1; }},
      {CODE(I2_CONTINUOUS), [](auto& c) { c.i2_continuous_q16 += 1; }},
      {CODE(TORQUE_MAX), [](auto& c) { c.torque_max_q16 = 0; }},
      {CODE(Q_ORDER), [](auto& c) { c.q_min_q24 = c.q_max_q24; }},
      {CODE(Q_RANGE), [](auto& c) { c.q_min_q24 = -(64 << 24) - 1; }},
      {CODE(Q_MARGIN), [](auto& c) { c.q_margin_q24 = (16 << 24) + 1; }},
      {CODE(DQ_MAX), [](auto& c) { c.dq_max_q16 = 0; }},
      {CODE(KP_MAX), [](auto& c) { c.kp_max_q16 = -1; }},
      {CODE(KD_MAX), [](auto& c) { c.kd_max_q16 = -1; }},
      {CODE(DAMP_KD), [](auto& c) { c.damp_kd_q16 = -1; }},
      {CODE(FC_COULOMB), [](auto& c) { c.fc_coulomb_q16 = -1; }},
      {CODE(FC_VISCOUS), [](auto& c) { c.fc_viscous_q16 = -1; }},
      {CODE(FC_INV_BAND), [](auto& c) { c.fc_inv_band_q16 = -1; }},
      {CODE(FC_MAX), [](auto& c) { c.fc_max_q16 = c.current_max_q16 + 1; }},
      {CODE(VBUS_MIN), [](auto& c) { c.vbus_min_q16 = 0; }},
      {CODE(VBUS_MAX), [](auto& c) { c.vbus_max_q16 = 120 * 65536 + 1; }},
      {CODE(I2T_LIMIT), [](auto& c) { c.i2t_limit_q16 = 0; }},
      {CODE(I2T_TRIP), [](auto& c) { c.i2t_trip_q16 = c.i2t_limit_q16 - 1; }},
      {CODE(INV_TICK_RATE), [](auto& c) { c.inv_tick_rate_q32 = 0; }},
      {CODE(REFERENCE_STEP), [](auto& c) { c.dq_max_q16 = (1 << 24) - 1; }},  // 256 rad/s at 40 kHz
      {CODE(EXTRAPOLATION_TICKS), [](auto& c) { c.extrapolation_ticks = 4096; }},
      {CODE(BLEND_TICKS), [](auto& c) { c.blend_ticks = 32768; }},
      {CODE(OVERCURRENT_TICKS), [](auto& c) { c.overcurrent_ticks = 0; }},
      {CODE(ADC_SATURATION_TICKS), [](auto& c) { c.adc_saturation_ticks = 0; }},
      {CODE(WATCHDOG_TICKS), [](auto& c) { c.watchdog_ticks = 0; }},
      {CODE(ADC_OFFSET_NOMINAL), [](auto& c) { c.adc_offset_nominal = c.adc_max; }},
      {CODE(ADC_MAX_16_BIT), [](auto& c) { c.adc_max = 65536; }},
      {CODE(ADC_OFFSET_TOLERANCE), [](auto& c) { c.adc_offset_tolerance = -1; }},
      {CODE(WATCHDOG_TICKS_MAX), [](auto& c) { c.watchdog_ticks = 0x80000001u; }},  // UINT32_MAX never fires
      {CODE(OFFSET_TOLERANCE_TRIP), [](auto& c) {  // the tolerance's current one count at or above the trip
         c.adc_offset_tolerance = static_cast<int32_t>((int64_t{c.current_trip_q16} << 8) / c.amp_per_count_q24) + 1;
       }},
  };
  const dmc_fw_config good = makeConfig(hipPitch());
  std::set<int> covered = {DMC_FW_CONFIG_NULL};
  EXPECT_EQ(dmc_fw_config_check(nullptr), DMC_FW_CONFIG_NULL);
  EXPECT_STREQ(dmc_fw_config_error_name(DMC_FW_CONFIG_NULL), "DMC_FW_CONFIG_NULL");
  for (const auto& k : cases) {
    dmc_fw_config c = good;
    k.edit(c);
    EXPECT_EQ(dmc_fw_config_check(&c), k.code) << k.name;
    EXPECT_STREQ(dmc_fw_config_error_name(k.code), k.name);
    EXPECT_STRNE(dmc_fw_config_error_description(k.code), "?") << k.name;
    EXPECT_TRUE(covered.insert(k.code).second) << k.name << " twice";
    expectInitReports(c, k.code, k.name);  // dmc_fw_init runs the same check
  }
  expectInitReports(good, DMC_FW_CONFIG_OK, "DMC_FW_CONFIG_OK");
  for (int code = 1; code < DMC_FW_CONFIG_ERROR_COUNT; ++code) EXPECT_EQ(covered.count(code), 1u) << "code " << code;
  EXPECT_STREQ(dmc_fw_config_error_name(DMC_FW_CONFIG_OK), "DMC_FW_CONFIG_OK");
  EXPECT_STREQ(dmc_fw_config_error_name(static_cast<dmc_fw_config_error>(DMC_FW_CONFIG_ERROR_COUNT)), "?");
#undef CODE
}

// The bounds of the new checks themselves: the last accepted value of each passes.
TEST(Config, TheAdcWatchdogAndToleranceBoundsAcceptTheirLastValidValue) {
  const dmc_fw_config good = makeConfig(hipPitch());
  const std::vector<std::pair<const char*, std::function<void(dmc_fw_config&)>>> edits = {
      {"adc_max 65535", [](auto& c) { c.adc_max = 65535; }},
      {"adc_offset_nominal 1", [](auto& c) { c.adc_offset_nominal = 1; }},
      {"adc_offset_nominal adc_max - 1", [](auto& c) { c.adc_offset_nominal = c.adc_max - 1; }},
      {"adc_offset_tolerance 0", [](auto& c) { c.adc_offset_tolerance = 0; }},
      {"watchdog_ticks 2^31", [](auto& c) { c.watchdog_ticks = 0x80000000u; }},
      {"adc_offset_tolerance: the last count whose current is below the trip", [](auto& c) {
         int32_t t = static_cast<int32_t>((int64_t{c.current_trip_q16} << 8) / c.amp_per_count_q24) + 1;
         while (dmc_fw_round_shift(int64_t{t} * c.amp_per_count_q24, 8) >= c.current_trip_q16) --t;  // the tick's rounding
         c.adc_offset_tolerance = t;
       }},
  };
  for (const auto& [what, edit] : edits) {
    dmc_fw_config c = good;
    edit(c);
    EXPECT_EQ(dmc_fw_config_check(&c), DMC_FW_CONFIG_OK) << what;
  }
  dmc_fw_config c = good;
  c.adc_offset_nominal = 0;
  EXPECT_EQ(dmc_fw_config_check(&c), DMC_FW_CONFIG_ADC_OFFSET_NOMINAL);
  c.adc_offset_nominal = INT32_MIN;  // would overflow adc - offset in the tick
  EXPECT_EQ(dmc_fw_config_check(&c), DMC_FW_CONFIG_ADC_OFFSET_NOMINAL);
  c = good;
  c.watchdog_ticks = UINT32_MAX;
  EXPECT_EQ(dmc_fw_config_check(&c), DMC_FW_CONFIG_WATCHDOG_TICKS_MAX);
  // The tolerance's current exactly at the trip is refused (the tick trips above it: no margin left for the
  // noise), one Q16 step above it passes.
  c = good;
  c.adc_offset_tolerance = 1877;
  c.current_trip_q16 = static_cast<int32_t>(dmc_fw_round_shift(int64_t{1877} * c.amp_per_count_q24, 8));
  ASSERT_GE(c.current_trip_q16, c.current_max_q16);
  EXPECT_EQ(dmc_fw_config_check(&c), DMC_FW_CONFIG_OFFSET_TOLERANCE_TRIP);
  c.current_trip_q16 += 1;
  EXPECT_EQ(dmc_fw_config_check(&c), DMC_FW_CONFIG_OK);
}

// A physical configuration that passes every physical check but not the target's: the host message says
// which check, by name. At 1 kHz, 255 rad/s is a quarter radian per tick: too large a reference step.
TEST(Config, TheHostMessageNamesTheTargetCheckThatFailed) {
  dmc_fw_physical_config p = hipPitch();
  p.tick_rate_hz = 1000.0;
  p.current_bandwidth_hz = 100.0;
  p.dq_max = 255.0;
  dmc_fw_config c;
  char err[256] = {0};
  EXPECT_EQ(dmc_fw_config_from_physical(&p, &c, err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("DMC_FW_CONFIG_REFERENCE_STEP"), std::string::npos) << err;
  EXPECT_NE(std::string(err).find(dmc_fw_config_error_description(DMC_FW_CONFIG_REFERENCE_STEP)), std::string::npos)
      << err;
}
