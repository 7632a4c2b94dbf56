# Experiment C's hand-made motion (motions/sideways.yaml, paper Fig. 8-9) for TALOS
# (robots/talos/robot.yaml), in its own scene (tools/experiments/robots.yaml says why): sitting on a 2 cm
# table top low enough for the soles to stand on the ground, the feet tucked back under the knees (the
# posture sitting_feet_down). The same four cycles of 3 cm rightward and the same timing as dmc_jaxon's,
# with the feet, not the hands, carrying the robot while the seat is up: TALOS's shoulders and elbows (22.3
# and 17.9 Nm) hold about 170 N of palm force, a fifth of its weight, and the palms' max_normal_force (80 N
# each) caps what the plan asks of them. Each cycle: the weight onto the soles and palms, the thighs lifted
# 2 cm, moved 3 cm right and landed (the unsensed thighs take the landing), then each hand steps 3 cm right
# (lifted 1 cm: the wrist pitch arm_*_7 sits near the end of its range in this posture, and a 3 cm lift
# with the palm's orientation kept leaves it).
# The feet never step: they stand where the posture put them, 6 cm right of neutral, and the seat passes
# over them (the hip roll goes from -0.27 to +0.27 rad; the seat patches' normals tilt with it, up to 15
# degrees). Why (session 21, nominal plant, seeds 1-3, % of the planned 12 cm; unless said otherwise with
# the thigh contacts shortened to the part on the top, 0.04 .. 0.16 m below the hip axis):
#   * a foot's sideways step while seated turns its thigh about the hip roll axis, and the thigh's seat
#     contact sticks: the seat is pushed back about 1 cm per cycle. Each foot stepping after the landing:
#     82-95 %; both feet at once: 80-84 %; with that roll-back planned (0.71 cm, the thigh's contact depth
#     over the foot's below the roll axis): 82-83 %;
#   * the feet planted from the neutral posture: 107-115 %, and the hip roll reaches its limit (0.50 of
#     0.52 rad) in the fourth cycle, where the robot rocks back 0.1 rad;
#   * planted 6 cm to the right: 98-102 % with the shortened thigh contacts, 104-109 % with the side
#     file's (this file); at -40 % and +40 % friction 109 and 102 %, the contacts 50 ms early and late 102
#     and 105 % (seed 1).
format: 1
dt: 0.002
ramp_s: 0.25
setup:
  - {t: 0.0, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, rleg_sole, lleg_sole], hands: {rleg_sole: [0.0, 0.0, 0.0], lleg_sole: [0.0, 0.0, 0.0]}}
  - {t: 0.5}
cycles: 4
cycle:
  # Weight onto the feet and hands (the thighs' load ramps out over the last ramp_s), then lift, shift, land.
  - {t: 0.6, contacts: [rarm_palm, larm_palm, rleg_sole, lleg_sole]}
  - {t: 1.0, root: [0.0, 0.0, 0.02]}
  - {t: 1.6, root: [0.0, -0.03, 0.02]}
  - {t: 2.0, root: [0.0, -0.03, 0.0], contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, rleg_sole, lleg_sole]}
  # The hands follow, one at a time. The feet stay where they stand (see above).
  - {t: 2.5, contacts: [larm_palm, rleg_thigh_back, lleg_thigh_back, rleg_sole, lleg_sole]}
  - {t: 2.9, hands: {rarm_palm: [0.0, -0.015, 0.01]}}
  - {t: 3.3, hands: {rarm_palm: [0.0, -0.03, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, rleg_sole, lleg_sole]}
  - {t: 3.8, contacts: [rarm_palm, rleg_thigh_back, lleg_thigh_back, rleg_sole, lleg_sole]}
  - {t: 4.2, hands: {larm_palm: [0.0, -0.015, 0.01]}}
  - {t: 4.6, hands: {larm_palm: [0.0, -0.03, 0.0]}, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, rleg_sole, lleg_sole]}
end_hold_s: 1.0
