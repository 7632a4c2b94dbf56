# Experiment C's hand-made motion (paper Fig. 8-9): shuffling rightward (-y) while sitting on the table.
# Each cycle puts the weight on the hands, lifts the thighs 2 cm, moves the pelvis 3 cm right, lands the
# thighs (the unsensed contacts take the impact), then steps each hand 3 cm right. The setup first moves
# both hands forward under the centre of mass, so that the hands alone can carry the robot.
# It also leans the chest 0.1 rad forward (CHEST_JOINT1, from t = 0 to 0.5 s; kept by every later keyframe).
# Why: sitting upright puts the centre of mass only 1.1 cm in front of the thighs' rearmost support (the
# back of the thigh 4 cm past the hip); while a hand steps, the modified ZMP cannot go behind that edge, so
# a centimetre of model error (link centres of mass) tips the robot back onto its buttocks, where it slides
# and stalls (six of the robustness suite's twenty draws, robustness.py). The lean moves the planned centre
# of mass 1.1 cm forward (2.2 cm of margin). 0.1 and 0.2 rad were tried once each; 0.2 loads the hands too
# far forward (80 % of the planned distance, nominal).
# Displacements are world-frame (m) from the initial sitting posture; see sim/keyframes.hpp.
format: 1
dt: 0.002
ramp_s: 0.25
setup:
  - {t: 0.0, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back]}
  - {t: 0.5, contacts: [larm_palm, rleg_thigh_back, lleg_thigh_back], joints: {CHEST_JOINT1: 0.1}}
  - {t: 0.9, hands: {rarm_palm: [0.035, 0.0, 0.03]}}
  - {t: 1.3, hands: {rarm_palm: [0.07, 0.0, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back]}
  - {t: 1.8, contacts: [rarm_palm, rleg_thigh_back, lleg_thigh_back]}
  - {t: 2.2, hands: {larm_palm: [0.035, 0.0, 0.03]}}
  - {t: 2.6, hands: {larm_palm: [0.07, 0.0, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back]}
cycles: 4
cycle:
  # Weight onto the hands (the thighs' load ramps out over the last ramp_s), then lift, shift, land.
  - {t: 0.6, contacts: [rarm_palm, larm_palm]}
  - {t: 1.0, root: [0.0, 0.0, 0.02]}
  - {t: 1.6, root: [0.0, -0.03, 0.02]}
  - {t: 2.0, root: [0.0, -0.03, 0.0], contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back]}
  # The hands follow, one at a time.
  - {t: 2.5, contacts: [larm_palm, rleg_thigh_back, lleg_thigh_back]}
  - {t: 2.9, hands: {rarm_palm: [0.0, -0.015, 0.03]}}
  - {t: 3.3, hands: {rarm_palm: [0.0, -0.03, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back]}
  - {t: 3.8, contacts: [rarm_palm, rleg_thigh_back, lleg_thigh_back]}
  - {t: 4.2, hands: {larm_palm: [0.0, -0.015, 0.03]}}
  - {t: 4.6, hands: {larm_palm: [0.0, -0.03, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back]}
end_hold_s: 1.0
