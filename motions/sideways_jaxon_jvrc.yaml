# Experiment C's hand-made motion (motions/sideways.yaml, paper Fig. 8-9) for the shared JAXON
# (robots/jaxon_jvrc/robot.yaml): the same four cycles of 3 cm rightward, the same timing and chest lean
# offset (0.1 rad on top of the posture's 0.4), with two differences, each with its reason:
#   * the buttocks are a planned contact (pelvis_seat, estimated like the thighs): this model's planned
#     centre of mass sits on its thighs' rearmost support (0.2 cm behind it) even with the chest leaned
#     0.5 rad (dmc_jaxon's: 2.5 cm in front of it), so whenever a hand is lifted the thighs and one hand
#     cannot carry it; planned on the thighs alone it rolled back onto the buttocks and fell off the table
#     at 4 s. The buttocks break and make with the thighs.
#   * the setup moves the hands 5 cm forward (dmc_jaxon: 7 cm), which puts the palms' centres 1.4 cm in
#     front of the planned centre of mass for the phases the hands carry the robot alone. This window is
#     narrow (session 18, nominal plant, seed 1): 3 cm fell forward, 6 cm and 7 cm fell backward while the
#     hands carried it; 4, 4.5 and 5 cm held (95, 92 and 94 % of the planned distance). The same with the
#     gyro's second filter stage (OnlineSystemConfig::gyroDerivativeStages), re-measured.
format: 1
dt: 0.002
ramp_s: 0.25
setup:
  - {t: 0.0, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
  - {t: 0.5, contacts: [larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat], joints: {CHEST_JOINT1: 0.1}}
  - {t: 0.9, hands: {rarm_palm: [0.025, 0.0, 0.03]}}
  - {t: 1.3, hands: {rarm_palm: [0.05, 0.0, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
  - {t: 1.8, contacts: [rarm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
  - {t: 2.2, hands: {larm_palm: [0.025, 0.0, 0.03]}}
  - {t: 2.6, hands: {larm_palm: [0.05, 0.0, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
cycles: 4
cycle:
  # Weight onto the hands (the thighs' load ramps out over the last ramp_s), then lift, shift, land.
  - {t: 0.6, contacts: [rarm_palm, larm_palm]}
  - {t: 1.0, root: [0.0, 0.0, 0.02]}
  - {t: 1.6, root: [0.0, -0.03, 0.02]}
  - {t: 2.0, root: [0.0, -0.03, 0.0], contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
  # The hands follow, one at a time.
  - {t: 2.5, contacts: [larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
  - {t: 2.9, hands: {rarm_palm: [0.0, -0.015, 0.03]}}
  - {t: 3.3, hands: {rarm_palm: [0.0, -0.03, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
  - {t: 3.8, contacts: [rarm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
  - {t: 4.2, hands: {larm_palm: [0.0, -0.015, 0.03]}}
  - {t: 4.6, hands: {larm_palm: [0.0, -0.03, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]}
end_hold_s: 1.0
