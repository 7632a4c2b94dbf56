// The controller tick against a double-precision model of the same law (computed from the physical
// configuration, not from the fixed-point parameters), its modes, its safety and its invariants.
#include "fw_test_support.hpp"

using namespace fwtest;

namespace {

struct Bench {
  dmc_fw_physical_config phys = hipPitch();
  dmc_fw_config cfg = makeConfig(phys);
  dmc_fw_state st;
  dmc_fw_outputs out{};
  uint16_t enc = 1000, seq = 1;
  uint16_t adc = 2048, vbusAdc = static_cast<uint16_t>(std::lround(80.0 / (100.0 / 4096.0)));
  Bench() { dmc_fw_init(&st, &cfg, enc, 0); }
  void tick() {
    const dmc_fw_inputs in{adc, vbusAdc, enc};
    dmc_fw_tick(&st, &cfg, &in, &out);
  }
  void ticks(int n) { for (int k = 0; k < n; ++k) tick(); }
  void calibrate() { ticks(cfg.adc_calibration_ticks); }
  dmc_fw_rx_result send(uint8_t mode, double q, double dq, double tau, double kp, double kd, uint8_t flags = 0) {
    const auto f = commandFrame(seq++, mode, q, dq, tau, kp, kd, 0, flags);
    return dmc_fw_receive(&st, &cfg, f.data(), f.size());
  }
  double ampPerCount() const { return phys.adc_amp_per_count; }
};

}  // namespace

TEST(Controller, EncoderAngleIsMultiTurnAndMatchesTheGearedAngle) {
  Bench b;
  const double radPerCount = 2 * M_PI / (b.phys.encoder_counts_per_rev * b.phys.gear_ratio);
  int64_t total = 0;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> step(-b.cfg.encoder_max_step, b.cfg.encoder_max_step);
  for (int k = 0; k < 200000; ++k) {  // wanders over many 16-bit wraps
    const int s = k < 100000 ? std::abs(step(rng)) : step(rng);
    total += s;
    b.enc = static_cast<uint16_t>(static_cast<uint16_t>(b.enc + s));
    b.tick();
    ASSERT_NEAR(q24(b.st.q_q24), static_cast<double>(total) * radPerCount, 2e-7) << k;
  }
  EXPECT_GT(std::abs(total), 4 * 65536);
  EXPECT_EQ(b.st.faults & DMC_FW_FAULT_ENCODER_JUMP, 0);
}

TEST(Controller, VelocityFilterMatchesTheDoublePrecisionLowPass) {
  Bench b;
  const double dt = 1.0 / b.phys.tick_rate_hz;
  const double alpha = 1.0 - std::exp(-2 * M_PI * b.phys.velocity_cutoff_hz * dt);
  double vf = 0.0, qPrev = 0.0;
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int> step(-20, 40);
  for (int k = 0; k < 20000; ++k) {
    b.enc = static_cast<uint16_t>(b.enc + step(rng));
    b.tick();
    const double q = q24(b.st.q_q24);
    vf += alpha * ((q - qPrev) / dt - vf);  // same input angle, exact arithmetic
    qPrev = q;
    ASSERT_NEAR(q16(b.st.dq_q16), vf, 2e-3) << k;  // a few Q16 LSB accumulated in the filter state
  }
}

TEST(Controller, CurrentMeasurementUsesTheCalibratedOffset) {
  Bench b;
  b.adc = 2051;  // the real zero-current reading differs from the nominal 2048
  b.calibrate();
  EXPECT_EQ(b.st.adc_offset, 2051);
  EXPECT_EQ(b.st.faults, 0);
  for (int counts : {-1500, -7, 0, 1, 640, 2000}) {
    b.adc = static_cast<uint16_t>(2051 + counts);
    b.tick();
    EXPECT_NEAR(q16(b.st.i_q16), counts * b.ampPerCount(), 1.0 / 65536) << counts;
  }
}

TEST(Controller, CalibrationOutsideToleranceIsASensorFault) {
  Bench b;
  b.adc = 2048 + 300;  // tolerance is 100 counts
  b.calibrate();
  EXPECT_TRUE(b.st.faults & DMC_FW_FAULT_CALIBRATION);
  b.send(DMC_FW_MODE_POSITION, 0, 0, 0, 100, 1);
  b.tick();
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_BRAKE);
}

// The bridge is off while the offset is calibrated: a current above the trip then is a back-driven motor's
// through the diodes (no offset inside its tolerance reads as one: config code 50), and the offset averaged
// over it is wrong. It latches the permanent calibration fault beside the over-current: clearing the faults
// must not bring the joint back under control with that offset.
TEST(Controller, AnOvercurrentWhileTheOffsetIsCalibratedIsAPermanentCalibrationFault) {
  Bench b;
  ASSERT_GT(b.cfg.adc_calibration_ticks, static_cast<int32_t>(b.cfg.overcurrent_ticks) + 10);
  const int trip = static_cast<int>(std::ceil(b.phys.current_trip / b.ampPerCount())) + 5;
  b.adc = static_cast<uint16_t>(2048 + std::min(trip, 2046));
  b.ticks(b.cfg.overcurrent_ticks);
  EXPECT_EQ(b.st.faults, DMC_FW_FAULT_OVERCURRENT | DMC_FW_FAULT_CALIBRATION);
  b.adc = 2048;
  b.calibrate();  // the rest of the calibration and beyond, at zero current
  EXPECT_EQ(b.st.calibration_left, 0);
  dmc_fw_clear_faults(&b.st);
  b.send(DMC_FW_MODE_POSITION, 0, 0, 0, 100, 1);
  b.tick();
  EXPECT_EQ(b.out.faults, DMC_FW_FAULT_CALIBRATION);
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_BRAKE);

  // A run that starts in the calibration's last tick and trips after it: its first sample was averaged
  // into the offset, so it latches the calibration fault too.
  Bench e;
  e.ticks(e.cfg.adc_calibration_ticks - 1);
  e.adc = static_cast<uint16_t>(2048 + std::min(trip, 2046));
  e.tick();
  EXPECT_EQ(e.st.calibration_left, 0);
  e.ticks(e.cfg.overcurrent_ticks - 1);
  EXPECT_EQ(e.st.faults, DMC_FW_FAULT_OVERCURRENT | DMC_FW_FAULT_CALIBRATION);

  // The negative control: an offset at the edge of its tolerance calibrates without a fault and the joint
  // follows its command; a current at the trip after the calibration is an ordinary, clearable over-current.
  Bench c;
  c.adc = static_cast<uint16_t>(2048 + c.cfg.adc_offset_tolerance);
  c.calibrate();
  EXPECT_EQ(c.st.faults, 0);
  c.send(DMC_FW_MODE_POSITION, 0, 0, 0, 100, 1);
  c.tick();
  EXPECT_EQ(c.out.mode, DMC_FW_MODE_POSITION);
  c.adc = static_cast<uint16_t>(2048 + c.cfg.adc_offset_tolerance + std::min(trip, 1900));
  c.ticks(c.cfg.overcurrent_ticks);
  EXPECT_EQ(c.st.faults, DMC_FW_FAULT_OVERCURRENT);
}

TEST(Controller, OneTickOfTheLawMatchesTheDoublePrecisionModel) {
  // From the controller's own state before each tick, a double-precision model computes i_ref and v from
  // the physical parameters; the fixed-point tick must agree within its quantization.
  Bench b;
  b.calibrate();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dt = 1.0 / b.phys.tick_rate_hz, ktr = b.phys.torque_constant * b.phys.gear_ratio;
  const double alpha = 1.0 - std::exp(-2 * M_PI * b.phys.velocity_cutoff_hz * dt);
  const double radPerCount = 2 * M_PI / (b.phys.encoder_counts_per_rev * b.phys.gear_ratio);
  const double w = 2 * M_PI * b.phys.current_bandwidth_hz;
  int compared = 0, heldHigh = 0, heldLow = 0, integrated = 0;
  for (int frame = 0; frame < 300; ++frame) {
    const uint8_t mode = (frame / 50) % 2 ? DMC_FW_MODE_CURRENT_TORQUE : DMC_FW_MODE_POSITION;
    const double qr = -0.8 + 1.5 * u(rng), dqr = 2.0 * u(rng), tau = 150 * u(rng), kp = 60 + 50 * u(rng), kd = 3 + 2 * u(rng);
    ASSERT_EQ(b.send(mode, qr, dqr, tau, kp, kd), DMC_FW_RX_OK);
    for (int k = 0; k < 80; ++k) {
      const dmc_fw_state pre = b.st;
      b.enc = static_cast<uint16_t>(b.enc + static_cast<int>(std::lround(30 * u(rng))));
      b.adc = static_cast<uint16_t>(2048 + std::lround(400 * u(rng)));
      b.tick();
      if (pre.blend_left != 0 || pre.mode != b.st.mode) continue;  // blending: checked separately
      // --- the model ---
      const int step = static_cast<int16_t>(static_cast<uint16_t>(b.enc - pre.enc_last));
      const double q = q24(pre.q0_q24) + (pre.enc_count + step) * radPerCount;
      const double dq = q16(pre.dq_q16) + alpha * ((q - q24(pre.q_q24)) / dt - q16(pre.dq_q16));
      const double i = (b.adc - pre.adc_offset) * b.ampPerCount();
      const double t = std::min<double>(pre.ticks_since_cmd + 1, 80);
      const double qext = q24(pre.cmd.q_ref_q24) + q16(pre.cmd.dq_ref_q16) * t * dt;
      const double ff = mode == DMC_FW_MODE_CURRENT_TORQUE ? q16(pre.cmd.tau_ref_q16) / ktr : 0.0;
      double iref = lawCurrent(b.phys, qext, q16(pre.cmd.dq_ref_q16), q, dq, q16(pre.cmd.kp_q16), q16(pre.cmd.kd_q16), ff);
      iref = std::clamp(iref, -b.phys.current_max, b.phys.current_max);
      const double vmax = 80.0 * b.phys.duty_max;
      const double vraw = b.phys.resistance * iref + ktr * dq + b.phys.inductance * w * (iref - i) + q16(pre.integ_q16);
      const double v = std::clamp(vraw, -vmax, vmax);
      ASSERT_NEAR(q24(b.st.q_q24), q, 1e-7);
      ASSERT_NEAR(q16(b.out.i_ref_q16), iref, 2e-3) << frame << ":" << k;
      ASSERT_NEAR(q16(b.out.v_cmd_q16), v, 2e-2) << frame << ":" << k;  // Ke r dq amplifies the dq LSBs
      ASSERT_NEAR(dmc_fw_duty_to_si(b.out.duty_q15), v / 80.0, 1e-3);
      ++compared;
      // The integrator: += Ki e (Ki = R w dt, V/A per tick) unless the voltage saturates with the error
      // pushing further into it (anti-windup: it holds), bounded by the voltage limit; either limit flags
      // DMC_FW_LIMIT_INTEGRATOR. At a limit's edge the quantized and the exact sums may decide apart.
      const double di = b.phys.resistance * w * dt * (iref - i), sum = q16(pre.integ_q16) + di;
      const double vbusMax = b.vbusAdc * b.phys.vbus_volt_per_count * b.phys.duty_max;  // the bus as sampled
      if (std::abs(std::abs(vraw) - vbusMax) < 2e-2 || std::abs(std::abs(sum) - vbusMax) < 1e-3) continue;
      const bool hold = (vraw > vbusMax && di > 0) || (vraw < -vbusMax && di <= 0);
      // Within Ki e's quantization: Ki's Q16 (half an LSB per A of error), i_ref's 2e-3 A, the sum's LSB.
      const double tol = std::ldexp(1.0, -17) * std::abs(iref - i) + b.phys.resistance * w * dt * 2e-3 + 2e-5;
      ASSERT_NEAR(q16(b.st.integ_q16), hold ? q16(pre.integ_q16) : std::clamp(sum, -vbusMax, vbusMax), tol)
          << frame << ":" << k;
      ASSERT_EQ((b.out.limits & DMC_FW_LIMIT_INTEGRATOR) != 0, hold || std::abs(sum) > vbusMax) << frame << ":" << k;
      (hold ? (vraw > 0 ? heldHigh : heldLow) : integrated) += 1;
    }
  }
  EXPECT_GT(compared, 20000);
  EXPECT_GT(heldHigh, 100);  // every branch ran, the hold at both rails
  EXPECT_GT(heldLow, 100);
  EXPECT_GT(integrated, 1000);
  RecordProperty("integrator_held_high_low_integrated",
                 std::to_string(heldHigh) + " " + std::to_string(heldLow) + " " + std::to_string(integrated));
}

TEST(Controller, FrictionCompensationMatchesTheDoublePrecisionModelAndReportsItsLimit) {
  // Gear-friction feed-forward i_fc = (tau_c sat(dq / band) + b dq) / (Kt r), bounded by max / (Kt r),
  // added in CURRENT_TORQUE when the frame asks for it -- and nowhere else. The firmware evaluates it in
  // its 2.5 kHz supervision slot (every 16th tick) and holds it in between; the model does the same.
  Bench b;
  b.phys.friction_comp_coulomb = 10.0;
  b.phys.friction_comp_viscous = 5.0;
  b.phys.friction_comp_band = 0.05;
  b.phys.friction_comp_max = 18.0;
  b.cfg = makeConfig(b.phys);
  dmc_fw_init(&b.st, &b.cfg, b.enc, 0);
  b.calibrate();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double ktr = b.phys.torque_constant * b.phys.gear_ratio;
  int compared = 0, limited = 0, linear = 0;
  double dqSlot = 0.0;  // the calibration ticks hold the joint still: the feed-forward starts at zero
  for (int frame = 0; frame < 200; ++frame) {
    const bool on = frame % 4 != 3;
    const uint8_t mode = frame % 8 == 5 ? DMC_FW_MODE_POSITION : DMC_FW_MODE_CURRENT_TORQUE;
    ASSERT_EQ(b.send(mode, q24(b.st.q_q24), 0.0, 40 * u(rng), 0.0, 0.0, on ? DMC_FW_FLAG_FRICTION_COMP : 0), DMC_FW_RX_OK);
    // From crawling (inside the Coulomb term's linear zone) to fast (past the bound).
    const double scale = std::pow(10.0, -2.5 + 3.0 * (0.5 + 0.5 * u(rng)));
    const int counts = static_cast<int>(std::lround(scale * 8 * u(rng)));
    const int every = frame % 2 ? 1 : 10;  // 1: up to 6 rad/s; 10: down to a few mrad/s
    for (int k = 0; k < 80; ++k) {
      const dmc_fw_state pre = b.st;
      b.enc = static_cast<uint16_t>(b.enc + (k % every == 0 ? counts : 0));
      b.tick();
      if ((b.st.tick & 15u) == 0u) dqSlot = q16(b.st.dq_q16);
      if (pre.blend_left != 0 || pre.mode != b.st.mode || b.st.blend_left != 0) continue;
      const double dq = dqSlot;
      double iref = mode == DMC_FW_MODE_CURRENT_TORQUE ? q16(pre.cmd.tau_ref_q16) / ktr : 0.0;
      bool clamp = false;
      if (on && mode == DMC_FW_MODE_CURRENT_TORQUE) {
        double fc = b.phys.friction_comp_coulomb * std::clamp(dq / b.phys.friction_comp_band, -1.0, 1.0) +
                    b.phys.friction_comp_viscous * dq;
        clamp = std::abs(fc) > b.phys.friction_comp_max + 1e-3;
        fc = std::clamp(fc, -b.phys.friction_comp_max, b.phys.friction_comp_max);
        iref += fc / ktr;
        if (std::abs(dq) < 0.9 * b.phys.friction_comp_band && dq != 0.0) ++linear;
      }
      ASSERT_NEAR(q16(b.out.i_ref_q16), iref, 2e-3) << frame << ":" << k << " dq " << dq;
      if (clamp) {
        EXPECT_TRUE(b.out.limits & DMC_FW_LIMIT_FRICTION_COMP) << frame << ":" << k;
        ++limited;
      }
      if (!on || mode != DMC_FW_MODE_CURRENT_TORQUE) {
        EXPECT_FALSE(b.out.limits & DMC_FW_LIMIT_FRICTION_COMP);
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(limited, 100);  // the bound was exercised ...
  EXPECT_GT(linear, 100);   // ... and so was the linear zone
}

TEST(Controller, AFrameWithAnUnknownFlagIsRejectedAndChangesNothing) {
  Bench b;
  b.calibrate();
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0.0, 0.0, 5.0, 1.0, 0.1), DMC_FW_RX_OK);
  const dmc_fw_command before = b.st.cmd;
  EXPECT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0.0, 0.0, 50.0, 1.0, 0.1, 0x80), DMC_FW_RX_OUT_OF_RANGE);
  EXPECT_EQ(b.st.rx.out_of_range, 1);
  EXPECT_EQ(b.st.cmd.tau_ref_q16, before.tau_ref_q16);
}

TEST(Controller, PositionReferenceIsExtrapolatedWithTheVelocityReferenceForOneFrame) {
  Bench b;
  b.calibrate();
  const double kp = 100.0, dqr = 1.5, dt = 1.0 / b.phys.tick_rate_hz;
  ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, 0.2, dqr, 0, kp, 0), DMC_FW_RX_OK);
  for (int k = 1; k <= 200; ++k) {  // encoder still: q = 0
    b.tick();
    const double t = std::min(k, 80) * dt;
    ASSERT_NEAR(q16(b.out.i_ref_q16), kp * (0.2 + dqr * t), 1e-3) << k;
  }
}

TEST(Controller, ModesOffDampBrake) {
  Bench b;
  b.calibrate();
  b.tick();
  EXPECT_EQ(b.out.pwm_enable, 0);  // OFF until commanded
  EXPECT_EQ(b.out.duty_q15, 0);
  ASSERT_EQ(b.send(DMC_FW_MODE_DAMP, 0, 0, 0, 0, 0), DMC_FW_RX_OK);
  for (int k = 0; k < 400; ++k) {  // moving at a steady speed
    b.enc = static_cast<uint16_t>(b.enc + 10);
    b.tick();
  }
  const double dq = q16(b.st.dq_q16);
  EXPECT_GT(dq, 0.5);
  EXPECT_NEAR(q16(b.out.i_ref_q16), -b.phys.damp_kd * dq, 1e-3);  // damping opposes the motion
  EXPECT_EQ(b.out.pwm_enable, 1);
  ASSERT_EQ(b.send(DMC_FW_MODE_BRAKE, 0, 0, 0, 0, 0), DMC_FW_RX_OK);
  b.tick();
  EXPECT_EQ(b.out.pwm_enable, 1);
  EXPECT_EQ(b.out.duty_q15, 0);
  ASSERT_EQ(b.send(DMC_FW_MODE_OFF, 0, 0, 0, 0, 0), DMC_FW_RX_OK);
  b.tick();
  EXPECT_EQ(b.out.pwm_enable, 0);
}

TEST(Controller, ModeChangesAreBumpless) {
  Bench b;
  b.calibrate();
  // POSITION holding 0.1 rad away: a large stiff current; then CURRENT_TORQUE with zero torque and low
  // gains. Without blending the reference would jump by ~20 A in one tick.
  ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, 0.1, 0, 0, 200, 0), DMC_FW_RX_OK);
  b.ticks(79);
  const double before = q16(b.out.i_ref_q16);
  ASSERT_GT(before, 15.0);
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0.1, 0, 0, 5, 0), DMC_FW_RX_OK);
  double prev = before, maxJump = 0;
  for (int k = 0; k < 200; ++k) {
    b.tick();
    maxJump = std::max(maxJump, std::abs(q16(b.out.i_ref_q16) - prev));
    prev = q16(b.out.i_ref_q16);
  }
  EXPECT_LT(maxJump, 1.1 * (before - 0.5) / b.cfg.blend_ticks + 1e-3);  // a linear ramp over blend_ticks
  EXPECT_NEAR(prev, 5 * 0.1, 1e-3);                                     // then the new law exactly
}

TEST(Controller, WatchdogFallsBackToDampAndTheFaultLatches) {
  Bench b;
  b.calibrate();
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 20, 5, 0.5), DMC_FW_RX_OK);
  b.ticks(static_cast<int>(b.cfg.watchdog_ticks));
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_CURRENT_TORQUE);
  b.tick();
  EXPECT_TRUE(b.out.faults & DMC_FW_FAULT_WATCHDOG);
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_DAMP);
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 20, 5, 0.5), DMC_FW_RX_OK);  // a new command alone
  b.tick();
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_DAMP);  // ... does not clear a latched fault
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 20, 5, 0.5, DMC_FW_FLAG_CLEAR_FAULTS), DMC_FW_RX_OK);
  b.tick();
  EXPECT_EQ(b.out.faults, 0);
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_CURRENT_TORQUE);
}

TEST(Controller, OvercurrentTripsAfterItsPersistenceAndLatches) {
  Bench b;
  b.calibrate();
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 0, 0, 0), DMC_FW_RX_OK);
  const int trip = static_cast<int>(std::ceil(b.phys.current_trip / b.ampPerCount())) + 5;
  b.adc = static_cast<uint16_t>(2048 + std::min(trip, 2046));
  b.ticks(b.cfg.overcurrent_ticks - 1);
  EXPECT_EQ(b.out.faults & DMC_FW_FAULT_OVERCURRENT, 0);
  b.tick();
  EXPECT_TRUE(b.out.faults & DMC_FW_FAULT_OVERCURRENT);
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_DAMP);
  b.adc = 2048;
  b.ticks(100);
  EXPECT_TRUE(b.out.faults & DMC_FW_FAULT_OVERCURRENT);  // latched
  dmc_fw_clear_faults(&b.st);
  b.tick();
  EXPECT_EQ(b.out.faults, 0);
}

TEST(Controller, EncoderJumpAndAdcRailAreSensorFaultsThatBrake) {
  {
    Bench b;
    b.calibrate();
    ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, 0, 0, 0, 100, 1), DMC_FW_RX_OK);
    b.enc = static_cast<uint16_t>(b.enc + b.cfg.encoder_max_step + 1);
    b.tick();
    EXPECT_TRUE(b.out.faults & DMC_FW_FAULT_ENCODER_JUMP);
    EXPECT_EQ(b.out.mode, DMC_FW_MODE_BRAKE);
    EXPECT_EQ(b.out.duty_q15, 0);
  }
  {
    Bench b;
    b.calibrate();
    ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, 0, 0, 0, 100, 1), DMC_FW_RX_OK);
    b.adc = 4095;
    b.ticks(b.cfg.adc_saturation_ticks);
    EXPECT_TRUE(b.out.faults & DMC_FW_FAULT_ADC_SATURATION);
    EXPECT_EQ(b.out.mode, DMC_FW_MODE_BRAKE);
  }
}

TEST(Controller, BusVoltageOutOfRangeFaultsWithinTheSupervisionPeriod) {
  // The bus voltage is supervised every 16th tick (0.4 ms at 40 kHz).
  for (double volts : {30.0, 99.0}) {
    Bench b;
    b.calibrate();
    b.ticks(20);
    ASSERT_EQ(b.out.faults, 0);
    b.vbusAdc = static_cast<uint16_t>(volts / (100.0 / 4096.0));
    b.ticks(16);
    EXPECT_TRUE(b.out.faults & (volts < 40 ? DMC_FW_FAULT_UNDERVOLTAGE : DMC_FW_FAULT_OVERVOLTAGE)) << volts;
  }
}

TEST(Controller, I2tDeratesTheCurrentLimitThenTrips) {
  Bench b;
  b.calibrate();
  // A stall at 60 A: (60^2 - 20^2) A^2 = 3200 A^2 above the rating; limit 2000 A^2 s, trip 4000 A^2 s.
  b.adc = static_cast<uint16_t>(2048 + std::lround(60.0 / b.ampPerCount()));
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 400, 0, 0), DMC_FW_RX_OK);
  int derateTick = -1, tripTick = -1;
  for (int k = 0; k < 80000 && tripTick < 0; ++k) {
    if (k % 80 == 79) b.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 400, 0, 0);
    b.tick();
    if (derateTick < 0 && (b.out.limits & DMC_FW_LIMIT_THERMAL)) {
      derateTick = k;
      EXPECT_NEAR(q16(b.out.i_ref_q16), b.phys.current_continuous, 1e-3);  // derated to the rating
    }
    if (b.out.faults & DMC_FW_FAULT_THERMAL) tripTick = k;
  }
  const double excess = 60.0 * 60.0 - 20.0 * 20.0;  // measured current is what heats
  EXPECT_NEAR(derateTick / 40000.0, b.phys.i2t_limit / excess, 2e-3);
  EXPECT_NEAR(tripTick / 40000.0, b.phys.i2t_trip / excess, 2e-3);
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_DAMP);
}

// Re-homing a hot joint keeps its I^2 t: the thermal fault and the derating come back at once (a fresh
// budget would give the hot winding the peak current again for the whole trip time), while power-up
// (dmc_fw_init) starts cold. The receive statistics and the tick counter carry over; the re-homed angle
// and a cleared encoder fault do not depend on the old state.
TEST(Controller, RehomingKeepsTheThermalBudgetAndTheStatistics) {
  Bench b;
  b.calibrate();
  b.adc = static_cast<uint16_t>(2048 + std::lround(60.0 / b.ampPerCount()));  // the stall of the test above
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 400, 0, 0), DMC_FW_RX_OK);
  for (int k = 0; k < 80000 && !(b.out.faults & DMC_FW_FAULT_THERMAL); ++k) {
    if (k % 80 == 79) b.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 400, 0, 0);
    b.tick();
  }
  ASSERT_TRUE(b.out.faults & DMC_FW_FAULT_THERMAL);
  b.st.faults |= DMC_FW_FAULT_ENCODER_JUMP;  // what re-homing is for
  const uint8_t junk[3] = {1, 2, 3};
  dmc_fw_receive(&b.st, &b.cfg, junk, sizeof junk);  // one rejected frame in the statistics
  ASSERT_EQ(b.st.rx.bad_length, 1);
  const int64_t hot = b.st.i2t_q16;
  const dmc_fw_rx_stats rx = b.st.rx;
  const uint32_t tick = b.st.tick;
  ASSERT_GT(hot, b.cfg.i2t_trip_q16);

  dmc_fw_rehome(&b.st, &b.cfg, 555, toQ(0.25, 24));
  EXPECT_EQ(b.st.i2t_q16, hot);
  EXPECT_EQ(b.st.faults, DMC_FW_FAULT_THERMAL);  // the encoder fault cleared, the thermal one re-derived
  EXPECT_EQ(b.st.derate, 1);
  EXPECT_EQ(std::memcmp(&b.st.rx, &rx, sizeof rx), 0);
  EXPECT_EQ(b.st.tick, tick);
  EXPECT_EQ(b.st.q_q24, toQ(0.25, 24));
  EXPECT_EQ(b.st.calibration_left, b.cfg.adc_calibration_ticks);  // the offset is calibrated again

  // A budget past the new configuration's range is bounded to it (2 trip, as supervise() bounds it).
  b.st.i2t_q16 = 5 * b.cfg.i2t_trip_q16;
  dmc_fw_rehome(&b.st, &b.cfg, 555, 0);
  EXPECT_EQ(b.st.i2t_q16, 2 * b.cfg.i2t_trip_q16);
  // A re-homing with a broken configuration (the joint shorted) does not cool the winding either: the
  // next one, with the good configuration, finds it as hot.
  dmc_fw_config broken = b.cfg;
  broken.magic ^= 1u;
  b.st.i2t_q16 = hot;
  dmc_fw_rehome(&b.st, &broken, 555, 0);
  EXPECT_EQ(b.st.faults, DMC_FW_FAULT_CONFIG);
  dmc_fw_rehome(&b.st, &b.cfg, 555, 0);
  EXPECT_EQ(b.st.i2t_q16, hot);
  EXPECT_EQ(b.st.faults, DMC_FW_FAULT_THERMAL);
  // Below the derating level nothing is latched; at power-up the estimate starts from zero.
  b.st.i2t_q16 = b.cfg.i2t_limit_q16 / 2;
  dmc_fw_rehome(&b.st, &b.cfg, 555, 0);
  EXPECT_EQ(b.st.faults, 0);
  EXPECT_EQ(b.st.derate, 0);
  dmc_fw_init(&b.st, &b.cfg, 555, 0);
  EXPECT_EQ(b.st.i2t_q16, 0);
  EXPECT_EQ(b.st.rx.accepted, 0);
}

TEST(Controller, RandomInputsAndFramesKeepEveryOutputInsideItsLimits) {
  // Random sensor readings and frames (some corrupted, some with out-of-range fields) with the current
  // loop running most of the time: every encoder step stays within encoder_max_step (a larger one latches
  // the permanent ENCODER_JUMP fault and only BRAKE would be left to test; the jump itself is tested in
  // EncoderJumpAndAdcRailAreSensorFaultsThatBrake), faults are rare and cleared often. The coverage counts
  // at the end make sure that every current-controlled mode ran its PI for a large share of the ticks.
  Bench b;
  std::mt19937_64 rng(11);
  const int maxStep = b.cfg.encoder_max_step;
  // Bus-voltage counts up to 65535 (1600 V): far beyond the rails, as a broken sensor could read.
  std::uniform_int_distribution<int> adc(0, 4095), vb(1700, 3850), vbWild(0, 65535), step(-maxStep, maxStep),
      slow(-20, 20), noise(-60, 60), byte(0, 255), pct(0, 99), permille(0, 999);
  std::uniform_real_distribution<double> u(-1, 1);
  const int32_t dutyMax = b.cfg.duty_max_q15;
  int ticksIn[DMC_FW_MODE_COUNT] = {0};
  const int n = 300000;
  for (int k = 0; k < n; ++k) {
    b.adc = static_cast<uint16_t>(permille(rng) < 995 ? 2048 + noise(rng) * 5 : adc(rng));
    b.vbusAdc = static_cast<uint16_t>(permille(rng) < 999 ? vb(rng) : vbWild(rng));  // 41 .. 94 V, or wild
    b.enc = static_cast<uint16_t>(b.enc + (pct(rng) == 0 ? step(rng) : slow(rng)));
    if (k % 80 == 0) {
      // Mode 5 is invalid; BRAKE and OFF rarer, so that the current-controlled modes dominate.
      const int m = pct(rng);
      const uint8_t mode = m < 30 ? DMC_FW_MODE_POSITION : m < 60 ? DMC_FW_MODE_CURRENT_TORQUE : m < 90 ? DMC_FW_MODE_DAMP
                         : m < 94 ? DMC_FW_MODE_BRAKE : m < 98 ? DMC_FW_MODE_OFF : 5;
      auto f = commandFrame(b.seq++, mode, 3 * u(rng), 30 * u(rng), 900 * u(rng), 3000 * std::abs(u(rng)),
                            200 * std::abs(u(rng)), 0, static_cast<uint8_t>(pct(rng) < 30 ? DMC_FW_FLAG_CLEAR_FAULTS : 0));
      if (pct(rng) < 10) f[static_cast<size_t>(byte(rng)) % f.size()] ^= static_cast<uint8_t>(byte(rng) | 1);
      dmc_fw_receive(&b.st, &b.cfg, f.data(), f.size());
    }
    if (k % 5000 == 4999) dmc_fw_clear_faults(&b.st);
    b.tick();
    ASSERT_LE(std::abs(static_cast<int32_t>(b.out.duty_q15)), dutyMax) << k;
    ASSERT_LE(dmc_fw_abs32(b.out.i_ref_q16), b.cfg.current_max_q16) << k;
    ASSERT_LE(dmc_fw_abs32(b.out.v_cmd_q16), std::min(dmc_fw_abs32(b.st.vbus_q16), b.cfg.vbus_max_q16)) << k;
    ASSERT_LT(b.out.mode, DMC_FW_MODE_COUNT);
    if (!b.out.pwm_enable) {
      ASSERT_EQ(b.out.duty_q15, 0);
    }
    ASSERT_EQ(b.out.limits & DMC_FW_LIMIT_ARITHMETIC, 0) << k;  // no intermediate ever saturated
    ASSERT_EQ(b.out.faults & DMC_FW_PERMANENT_FAULTS, 0) << k;  // nothing froze the run into BRAKE
    if (b.out.pwm_enable) ++ticksIn[b.out.mode];
  }
  for (uint8_t m : {DMC_FW_MODE_POSITION, DMC_FW_MODE_CURRENT_TORQUE, DMC_FW_MODE_DAMP})
    EXPECT_GT(ticksIn[m], n / 10) << "ticks with the PI running in mode " << int(m);
  EXPECT_GT(ticksIn[DMC_FW_MODE_BRAKE], 0);
}

namespace {

// The DAMP tick that the fault forces, from the state after it (the same tick's sensed values): i_ref =
// -damp_kd dq, then the current PI with its integrator cleared (R i_ref + Ke r dq + L w (i_ref - i)).
void expectDampTickWithClearedIntegrator(const Bench& b) {
  const double ktr = b.phys.torque_constant * b.phys.gear_ratio, w = 2 * M_PI * b.phys.current_bandwidth_hz;
  const double dq = q16(b.st.dq_q16), i = q16(b.st.i_q16);
  const double iref = -b.phys.damp_kd * dq;
  const double vmax = 80.0 * b.phys.duty_max;
  const double v = std::clamp(b.phys.resistance * iref + ktr * dq + b.phys.inductance * w * (iref - i), -vmax, vmax);
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_DAMP);
  EXPECT_NEAR(q16(b.out.i_ref_q16), iref, 2e-3);
  EXPECT_NEAR(q16(b.out.v_cmd_q16), v, 2e-2);
  EXPECT_NEAR(dmc_fw_duty_to_si(b.out.duty_q15), v / 80.0, 1e-3);
  EXPECT_EQ(b.st.blend_left, 0);
}

// Holds 35 A in POSITION (0.35 rad error, kp 100 A/rad) with the joint creeping, then measures a current
// above the trip level until one tick before the overcurrent fault.
void holdThirtyFiveAmpsThenApproachTheTrip(Bench& b, bool blendToDampFirst) {
  b.calibrate();
  ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, 0.35, 0, 0, 100, 1), DMC_FW_RX_OK);
  for (int k = 0; k < 60; ++k) {
    b.enc = static_cast<uint16_t>(b.enc + 5);
    b.tick();
  }
  ASSERT_GT(q16(b.out.i_ref_q16), 33.0);
  if (blendToDampFirst) {
    ASSERT_EQ(b.send(DMC_FW_MODE_DAMP, 0, 0, 0, 0, 0), DMC_FW_RX_OK);  // starts a blend
  }
  const int trip = static_cast<int>(std::ceil(b.phys.current_trip / b.ampPerCount())) + 5;
  b.adc = static_cast<uint16_t>(2048 + std::min(trip, 2046));
  for (int k = 0; k + 1 < b.cfg.overcurrent_ticks; ++k) {
    b.enc = static_cast<uint16_t>(b.enc + 5);
    b.tick();
  }
  ASSERT_EQ(b.out.faults, 0);
  ASSERT_GT(q16(b.out.i_ref_q16), 30.0);  // still the stiff current (blending away, if to DAMP)
}

}  // namespace

TEST(Controller, AFaultsFallbackActsOnTheTrippingTickWithoutABlend) {
  for (bool blendFirst : {false, true}) {  // from POSITION; and cancelling a commanded POSITION -> DAMP blend
    SCOPED_TRACE(blendFirst ? "blend to DAMP in progress" : "from POSITION");
    Bench b;
    holdThirtyFiveAmpsThenApproachTheTrip(b, blendFirst);
    for (int k = 0; k < 5; ++k) {  // the tripping tick and the ones after: DAMP's value, no decay
      b.enc = static_cast<uint16_t>(b.enc + 5);
      b.tick();
      ASSERT_TRUE(b.out.faults & DMC_FW_FAULT_OVERCURRENT);
      if (k == 0) {
        expectDampTickWithClearedIntegrator(b);
      } else {
        EXPECT_NEAR(q16(b.out.i_ref_q16), -b.phys.damp_kd * q16(b.st.dq_q16), 2e-3) << k;
      }
    }
  }
}

TEST(Controller, ThePositionLimitDropsTheOutwardVelocityReference) {
  // The joint at (and creeping past) a limit, the reference beyond it or extrapolated onto it with an
  // outward dq_ref: the D term must not push outward (kd dq_ref would hold the joint kd dq_ref / kp past
  // the limit). Compared tick by tick with the double-precision law (lawCurrent); inward dq_ref is kept.
  struct Case { double q0, qRef, dqRef; int encStep; };
  Bench proto;
  const double qMax = proto.phys.q_max, qMin = proto.phys.q_min, dt = 1.0 / proto.phys.tick_rate_hz;
  const Case cases[] = {{qMax, qMax + 0.1, 5.0, 0},        {qMax, qMax + 0.1, 5.0, 2},
                        {qMax, qMax - 0.00105, 5.0, 1},    {qMin, qMin - 0.1, -5.0, -2},
                        {qMax, qMax + 0.1, -5.0, 0},       {qMin, qMin - 0.1, 5.0, 0}};
  const double kp = 100.0, kd = 5.0;
  int outwardDropped = 0;
  for (const Case& k : cases) {
    Bench b;
    dmc_fw_init(&b.st, &b.cfg, b.enc, toQ(k.q0, 24));
    b.calibrate();
    ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, k.qRef, k.dqRef, 0, kp, kd), DMC_FW_RX_OK);
    for (int t = 1; t <= 80; ++t) {
      b.enc = static_cast<uint16_t>(b.enc + k.encStep);
      b.tick();
      const double q = q24(b.st.q_q24), dq = q16(b.st.dq_q16);
      const double qExt = q24(b.st.cmd.q_ref_q24) + q16(b.st.cmd.dq_ref_q16) * t * dt;
      const double iref = std::clamp(lawCurrent(b.phys, qExt, k.dqRef, q, dq, kp, kd), -b.phys.current_max, b.phys.current_max);
      ASSERT_NEAR(q16(b.out.i_ref_q16), iref, 2e-3) << k.q0 << " " << k.qRef << " " << k.dqRef << " tick " << t;
      const bool atMax = qExt >= qMax, atMin = qExt <= qMin;
      if ((atMax && k.dqRef > 0) || (atMin && k.dqRef < 0)) {
        ++outwardDropped;
        EXPECT_TRUE(b.out.limits & DMC_FW_LIMIT_POSITION);
        // Not outward: at most the spring back from where the joint already is, minus its damping.
        if (atMax) {
          EXPECT_LE(q16(b.out.i_ref_q16), kp * (qMax - q) - kd * dq + 2e-3) << t;
        } else {
          EXPECT_GE(q16(b.out.i_ref_q16), kp * (qMin - q) - kd * dq - 2e-3) << t;
        }
      }
    }
  }
  EXPECT_GT(outwardDropped, 3 * 80);
}

TEST(Controller, ReferencesAtTheInt32RailsAreRejectedAndTheLastGoodCommandStays) {
  // INT32_MIN is what x86 cvttsd2si makes of a NaN; INT32_MAX / INT32_MIN what a saturating conversion
  // makes of an overflow. Accepted, they would be clamped into full-scale commands (-200 Nm).
  Bench b;
  b.calibrate();
  ASSERT_EQ(b.send(DMC_FW_MODE_CURRENT_TORQUE, 0.1, 0.5, 20.0, 10.0, 1.0), DMC_FW_RX_OK);
  b.tick();
  const dmc_fw_command good = b.st.cmd;
  int rejected = 0;
  for (int field = 0; field < 5; ++field) {
    for (int32_t rail : {INT32_MIN, INT32_MAX}) {
      dmc_fw_command k{b.seq++, DMC_FW_MODE_CURRENT_TORQUE, 0, toQ(0.2, 24), toQ(1.0, 16), toQ(30.0, 16),
                       toQ(20.0, 16), toQ(2.0, 16)};
      int32_t* f[] = {&k.q_ref_q24, &k.dq_ref_q16, &k.tau_ref_q16, &k.kp_q16, &k.kd_q16};
      *f[field] = rail;
      const auto frame = rawCommandFrame(k);
      EXPECT_EQ(dmc_fw_receive(&b.st, &b.cfg, frame.data(), frame.size()), DMC_FW_RX_OUT_OF_RANGE)
          << "field " << field << " = " << rail;
      EXPECT_EQ(std::memcmp(&b.st.cmd, &good, sizeof good), 0) << "field " << field;
      EXPECT_EQ(b.st.rx.out_of_range, ++rejected);
    }
  }
  // One LSB inside the rails is an ordinary reference: accepted, and clamped as any other.
  dmc_fw_command k{b.seq++, DMC_FW_MODE_CURRENT_TORQUE, 0, toQ(0.2, 24), INT32_MIN + 1, INT32_MAX - 1, toQ(20.0, 16),
                   toQ(2.0, 16)};
  const auto frame = rawCommandFrame(k);
  ASSERT_EQ(dmc_fw_receive(&b.st, &b.cfg, frame.data(), frame.size()), DMC_FW_RX_OK);
  EXPECT_EQ(b.st.cmd.dq_ref_q16, -b.cfg.dq_max_q16);
  EXPECT_EQ(b.st.cmd.tau_ref_q16, b.cfg.torque_max_q16);
}

TEST(Controller, ACommandedBrakeStaysBrakeUnderAnyFaultAndOvervoltageBrakes) {
  {  // watchdog (not a sensor fault) with BRAKE commanded: the windings stay shorted, not DAMP
    Bench b;
    b.calibrate();
    ASSERT_EQ(b.send(DMC_FW_MODE_BRAKE, 0, 0, 0, 0, 0), DMC_FW_RX_OK);
    b.ticks(static_cast<int>(b.cfg.watchdog_ticks) + 1);
    ASSERT_TRUE(b.out.faults & DMC_FW_FAULT_WATCHDOG);
    EXPECT_EQ(b.out.mode, DMC_FW_MODE_BRAKE);
    EXPECT_EQ(b.out.pwm_enable, 1);
    EXPECT_EQ(b.out.duty_q15, 0);
  }
  for (double volts : {99.0, 30.0}) {  // over-voltage: BRAKE (DAMP would regenerate); under-voltage: DAMP
    Bench b;
    b.calibrate();
    ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, 0.1, 0, 0, 100, 1), DMC_FW_RX_OK);
    b.ticks(20);
    ASSERT_EQ(b.out.mode, DMC_FW_MODE_POSITION);
    b.vbusAdc = static_cast<uint16_t>(volts / (100.0 / 4096.0));
    b.ticks(16);
    const bool over = volts > 50;
    ASSERT_TRUE(b.out.faults & (over ? DMC_FW_FAULT_OVERVOLTAGE : DMC_FW_FAULT_UNDERVOLTAGE)) << volts;
    EXPECT_EQ(b.out.mode, over ? DMC_FW_MODE_BRAKE : DMC_FW_MODE_DAMP) << volts;
    EXPECT_EQ(b.out.pwm_enable, 1);
    if (over) {
      EXPECT_EQ(b.out.duty_q15, 0);
    }
  }
  EXPECT_EQ(DMC_FW_BRAKE_FAULTS, DMC_FW_SENSOR_FAULTS | DMC_FW_FAULT_OVERVOLTAGE);
  EXPECT_EQ(DMC_FW_SENSOR_FAULTS & DMC_FW_FAULT_OVERVOLTAGE, 0);  // still only the sensor faults
}

// A current fault under a commanded BRAKE damps: shorted windings would carry the back-EMF's current
// uncontrolled, DAMP's stays inside the current limit. A sensor fault still shorts them (DAMP needs a
// trustworthy current and velocity), and a commanded OFF stays OFF.
TEST(Controller, ACurrentFaultUnderACommandedBrakeDampsWithinTheCurrentLimit) {
  for (uint8_t commanded : {uint8_t{DMC_FW_MODE_BRAKE}, uint8_t{DMC_FW_MODE_OFF}}) {
    Bench b;
    b.calibrate();
    ASSERT_EQ(b.send(commanded, 0, 0, 0, 0, 0), DMC_FW_RX_OK);
    b.ticks(10);
    b.st.faults |= DMC_FW_FAULT_OVERCURRENT;  // as latched by protect(): the mapping is what is tested
    for (int k = 0; k < 200; ++k) {           // the joint backdriven, 5 counts a tick
      b.enc = static_cast<uint16_t>(b.enc + 5);
      b.tick();
    }
    if (commanded == DMC_FW_MODE_OFF) {
      EXPECT_EQ(b.out.mode, DMC_FW_MODE_OFF);
      EXPECT_EQ(b.out.pwm_enable, 0);
      continue;
    }
    EXPECT_EQ(b.out.mode, DMC_FW_MODE_DAMP);
    EXPECT_LE(std::abs(b.out.i_ref_q16), b.cfg.current_max_q16);
    EXPECT_LT(b.out.i_ref_q16, 0);  // damping: against the motion
    b.st.faults |= DMC_FW_FAULT_ENCODER_JUMP;
    b.tick();
    EXPECT_EQ(b.out.mode, DMC_FW_MODE_BRAKE);
  }
  {  // I^2 t likewise
    Bench b;
    b.calibrate();
    ASSERT_EQ(b.send(DMC_FW_MODE_BRAKE, 0, 0, 0, 0, 0), DMC_FW_RX_OK);
    b.st.faults |= DMC_FW_FAULT_THERMAL;
    b.tick();
    EXPECT_EQ(b.out.mode, DMC_FW_MODE_DAMP);
  }
  EXPECT_EQ(DMC_FW_CURRENT_FAULTS, DMC_FW_FAULT_OVERCURRENT | DMC_FW_FAULT_THERMAL);
}

TEST(Controller, AfterTheWatchdogExpiresARestartedSendersClearingFrameIsAcceptedWhateverItsSequence) {
  Bench b;
  b.calibrate();
  b.seq = 1000;
  ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1), DMC_FW_RX_OK);
  b.seq = 1;  // the sender restarts
  EXPECT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1), DMC_FW_RX_STALE);  // within the watchdog: replay
  b.ticks(static_cast<int>(b.cfg.watchdog_ticks));
  b.seq = 1;
  EXPECT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1), DMC_FW_RX_STALE);  // not yet expired
  b.tick();
  ASSERT_TRUE(b.out.faults & DMC_FW_FAULT_WATCHDOG);
  b.seq = 1;  // a late old frame that is no restart (it clears nothing) is still a replay
  EXPECT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1), DMC_FW_RX_STALE);
  b.seq = 1;
  ASSERT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1, DMC_FW_FLAG_CLEAR_FAULTS), DMC_FW_RX_OK);
  EXPECT_EQ(b.st.cmd.seq, 1);
  b.tick();
  EXPECT_EQ(b.out.faults, 0);
  EXPECT_EQ(b.out.mode, DMC_FW_MODE_POSITION);
  // Ordering is enforced again from the new sequence on.
  b.seq = 1;
  EXPECT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1), DMC_FW_RX_STALE);
  EXPECT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1), DMC_FW_RX_OK);  // seq 2
  // Also with OFF commanded (the watchdog does not fault then, but its counter runs): accepted.
  ASSERT_EQ(b.send(DMC_FW_MODE_OFF, 0.0, 0, 0, 0, 0), DMC_FW_RX_OK);  // seq 3
  b.ticks(static_cast<int>(b.cfg.watchdog_ticks) + 1);
  EXPECT_EQ(b.out.faults, 0);
  b.seq = 2;
  EXPECT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1), DMC_FW_RX_STALE);
  b.seq = 2;
  EXPECT_EQ(b.send(DMC_FW_MODE_POSITION, 0.0, 0, 0, 50, 1, DMC_FW_FLAG_CLEAR_FAULTS), DMC_FW_RX_OK);
}

TEST(Controller, StateFitsItsBudget) {
  EXPECT_LE(sizeof(dmc_fw_state), 256u);
  EXPECT_LE(sizeof(dmc_fw_config), 256u);
}
