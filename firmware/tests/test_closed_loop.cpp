// The controller closing the loop around a simulated DC motor + gear + load (fw_test_support.hpp), through
// its real inputs (ADC counts, encoder counter) and outputs (duty).
#include "fw_test_support.hpp"

using namespace fwtest;

namespace {
constexpr double kKtr = 0.0205 * 240;  // Nm per A at the joint
// Stiff position gains for a 0.9 kg m^2 joint: 9840 Nm/rad, damping ratio ~0.7.
constexpr double kStiffKp = 2000.0, kStiffKd = 27.0;
}  // namespace

TEST(ClosedLoop, CurrentLoopTracksAStepWithinAMillisecond) {
  Loop l(makeConfig(hipPitch()));
  l.plant.Jload = 1e4;  // effectively locked: no back-EMF
  l.calibrate();
  ASSERT_EQ(l.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, 20 * kKtr, 0, 0), DMC_FW_RX_OK);  // 20 A
  int rise = -1;
  for (int k = 0; k < 400; ++k) {
    l.tick();
    if (rise < 0 && l.plant.i >= 0.9 * 20.0) rise = k;
  }
  ASSERT_GE(rise, 0);
  EXPECT_LT(rise / 40000.0, 1e-3);
  EXPECT_NEAR(l.plant.i, 20.0, 0.1);
  RecordProperty("current_rise_time_us", std::to_string(rise * 25));
}

TEST(ClosedLoop, TheCurrentIntegratorRemovesAWindingResistanceError) {
  // A winding 30 % above its configured resistance (about 75 K warmer copper): the feed-forward R i_ref
  // falls short. The proportional term alone would settle where (R_cfg + Kp) i_ref = (R + Kp) i; the
  // integrator takes the rest out. The same loop with Ki = 0 lands on that analytic current (the check
  // that the plant really is off the configured R).
  const dmc_fw_physical_config phys = hipPitch();
  const double kp = phys.inductance * 2 * M_PI * phys.current_bandwidth_hz, target = 20.0;
  const double proportionalOnly = (phys.resistance + kp) * target / (1.3 * phys.resistance + kp);
  ASSERT_LT(proportionalOnly, target - 0.5);
  for (const bool integrator : {true, false}) {
    dmc_fw_config cfg = makeConfig(phys);
    if (!integrator) cfg.pi_ki_q16 = 0;
    Loop l(cfg);
    l.plant.R = 1.3 * phys.resistance;
    l.plant.Jload = 1e4;  // effectively locked: no back-EMF
    l.calibrate();
    for (int f = 0; f < 10; ++f) {  // 20 ms at 500 Hz: 80 of the PI's time constants (its zero at L / R)
      ASSERT_EQ(l.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, target * kKtr, 0, 0), DMC_FW_RX_OK);
      l.run(80 / 40000.0);
    }
    EXPECT_EQ(l.out.limits & (DMC_FW_LIMIT_VOLTAGE | DMC_FW_LIMIT_INTEGRATOR), 0) << integrator;
    EXPECT_NEAR(l.plant.i, integrator ? target : proportionalOnly, 0.1) << integrator;
  }
}

TEST(ClosedLoop, PositionModeTracksAMovingReference) {
  Loop l(makeConfig(hipPitch()));
  l.plant.coulomb = 5.0;  // some gear friction
  l.calibrate();
  const double A = 0.3, f = 0.5;
  double worst = 0.0;
  const int frames = 2000;  // 4 s at 500 Hz
  for (int n = 0; n < frames; ++n) {
    const double t = n / 500.0;
    const double q = A * std::sin(2 * M_PI * f * t), dq = A * 2 * M_PI * f * std::cos(2 * M_PI * f * t);
    ASSERT_EQ(l.send(DMC_FW_MODE_POSITION, q, dq, 0, kStiffKp, kStiffKd), DMC_FW_RX_OK);
    for (int k = 0; k < 80; ++k) {
      l.tick();
      if (n > 250) {
        const double tt = t + (k + 1) / 40000.0;
        worst = std::max(worst, std::abs(l.plant.q - A * std::sin(2 * M_PI * f * tt)));
      }
    }
  }
  EXPECT_LT(worst, 0.01);  // rad, with 5 Nm of Coulomb friction and no feed-forward
  RecordProperty("position_tracking_max_error_rad", std::to_string(worst));
}

TEST(ClosedLoop, CurrentTorqueModeRealizesTheTorqueReference) {
  Loop l(makeConfig(hipPitch()));
  const double kWall = 2e4;  // Nm/rad wall just past q = 0
  l.plant.externalTorque = [&](double, double q, double) { return q > 0 ? -kWall * q : 0.0; };
  l.calibrate();
  for (double tau : {50.0, 150.0, 300.0}) {
    // 0.3 s per level (300 Nm is 61 A: beyond the continuous rating, but inside its I^2 t budget);
    // the wall torque is averaged over the last 0.1 s. D damps the joint on the wall.
    double sum = 0.0;
    int n = 0;
    for (int f = 0; f < 150; ++f) {
      ASSERT_EQ(l.send(DMC_FW_MODE_CURRENT_TORQUE, 0, 0, tau, 0, 5.0), DMC_FW_RX_OK);
      l.run(80 / 40000.0, [&] {
        if (f >= 100) { sum += kWall * std::max(0.0, l.plant.q); ++n; }
      });
    }
    const double wallTorque = sum / n;
    EXPECT_EQ(l.out.limits & DMC_FW_LIMIT_THERMAL, 0);
    EXPECT_NEAR(wallTorque, tau, 0.01 * tau + 0.5) << tau;  // within 1 % (ADC quantum is 0.29 Nm)
    uint8_t sb[DMC_FW_STATE_FRAME_SIZE];
    ASSERT_EQ(dmc_fw_write_state(&l.st, &l.cfg, sb, sizeof sb), sizeof sb);
    dmc_fw_state_frame s;
    ASSERT_EQ(dmc_fw_decode_state(sb, sizeof sb, &s), DMC_FW_RX_OK);
    EXPECT_NEAR(dmc_fw_state_to_si(&s).tau, tau, 0.01 * tau + 0.5);  // Kt r i estimate reported back
  }
}

namespace {
/// A hammer (a 15 kg pendulum bob seen at the joint as an inertia) swinging into the link, which holds
/// q = 0. Returns the peak contact torque.
double impactPeak(uint8_t mode, double kp, double kd) {
  Loop l(makeConfig(hipPitch()));
  const double Jh = 15.0 * 0.4 * 0.4, kc = 3e4;  // 15 kg at 0.4 m; contact stiffness at the joint
  double qh = 0.02, wh = -3.0, peak = 0.0;        // starts 0.02 rad away, closing at 3 rad/s
  l.plant.externalTorque = [&](double, double q, double) { return q > qh ? -kc * (q - qh) : 0.0; };
  l.calibrate();
  for (int n = 0; n < 25; ++n) {  // settle 50 ms, commanded at 500 Hz like the whole-body layer does
    EXPECT_EQ(l.send(mode, 0, 0, 0, kp, kd), DMC_FW_RX_OK);
    l.run(80 / 40000.0);
  }
  for (int n = 0; n < 100; ++n) {  // 0.2 s
    if (l.send(mode, 0, 0, 0, kp, kd) != DMC_FW_RX_OK) ADD_FAILURE();
    for (int k = 0; k < 80; ++k) {
      l.tick();
      const double contact = l.plant.q > qh ? kc * (l.plant.q - qh) : 0.0;
      EXPECT_EQ(l.out.faults, 0);
      peak = std::max(peak, contact);
      wh += contact / Jh / 40000.0;  // the hammer, advanced with the same 25 us step
      qh += wh / 40000.0;
    }
  }
  return peak;
}
}  // namespace

TEST(ClosedLoop, LowGainTorqueControlAbsorbsAnImpactBetterThanStiffPositionControl) {
  const double stiff = impactPeak(DMC_FW_MODE_POSITION, kStiffKp, kStiffKd);
  const double soft = impactPeak(DMC_FW_MODE_CURRENT_TORQUE, 20.0, 2.0);
  EXPECT_GT(stiff, 10.0);
  // Here 471 vs 423 Nm (-10 %): the reflected rotor inertia (0.4 of the link's 0.9 kg m^2) is hit no matter
  // what the controller does; the gains only decide how hard the joint pushes back during the contact.
  EXPECT_LT(soft, 0.95 * stiff) << "stiff " << stiff << " Nm, torque control " << soft << " Nm";
  RecordProperty("impact_peak_position_Nm", std::to_string(stiff));
  RecordProperty("impact_peak_torque_Nm", std::to_string(soft));
}
