# Issue 7: plan experiment C's sideways shuffle by evolutionary search. The template (the hand-made motion)
# fixes the contact sequence: weight onto the hands, thighs lift, pelvis shifts right (-y), thighs land,
# each hand steps after it. The search moves seven numbers of each cycle -- joint-space keyframes via the
# root and hand displacements, and joint-torque keyframes (shoulder and hip offsets) -- with every
# candidate run in the torque-controlled co-simulation (firmware in CURRENT_TORQUE, online system on).
format: 1
scenario: ../scenarios/sitting_sideways.yaml
motion: ../motions/sideways.yaml
goal: {root_displacement_m: [0.0, -0.12]}   # over the motion's 4 cycles: 12 cm right, no drift forward/back
evaluation:
  cycles: 2          # the search runs the setup and two cycles (the goal scales to 6 cm); the best runs all 4
  end_hold_s: 0.5
  # The torque keyframes go back to zero where the template's phase ends (torque offsets are held until a
  # keyframe changes them).
  motion_edits:
    - "cycle.3.tau={RARM_JOINT2: 0, LARM_JOINT2: 0}"
    - "cycle.4.tau={RLEG_JOINT2: 0, LLEG_JOINT2: 0}"
limits: {contact_force_N: 1500, slip_scale_m: 0.01, slip_load_N: 20}
weights: {goal: 10, tracking: 5, fall: 20, slip: 2, torque: 5, velocity: 5, force: 5, effort: 1, invalid: 50}
variables:
  # The pelvis' rightward shift per cycle; the hands step by the same amount (half way at their lift).
  - name: shift
    lower: -0.045
    upper: -0.02
    keys: {cycle.2.root.1: 1, cycle.3.root.1: 1, cycle.5.hands.rarm_palm.1: 0.5, cycle.6.hands.rarm_palm.1: 1,
           cycle.8.hands.larm_palm.1: 0.5, cycle.9.hands.larm_palm.1: 1}
  # Forward (+x) correction per cycle, pelvis and hands alike (the hand-made motion drifts back).
  - name: forward
    lower: -0.006
    upper: 0.006
    initial: 0.0
    keys: {cycle.2.root.0: 1, cycle.3.root.0: 1, cycle.5.hands.rarm_palm.0: 0.5, cycle.6.hands.rarm_palm.0: 1,
           cycle.8.hands.larm_palm.0: 0.5, cycle.9.hands.larm_palm.0: 1}
  # How high the thighs lift.
  - name: lift
    lower: 0.008
    upper: 0.035
    keys: {cycle.1.root.2: 1, cycle.2.root.2: 1}
  # When the shift ends (s into the cycle; lift ends at 1.0, landing at 2.0).
  - name: shift_end_s
    lower: 1.3
    upper: 1.85
    step: 0.002
    keys: {cycle.2.t: 1}
  # How high each hand lifts as it steps.
  - name: hand_lift
    lower: 0.015
    upper: 0.045
    keys: {cycle.5.hands.rarm_palm.2: 1, cycle.8.hands.larm_palm.2: 1}
  # Joint-torque keyframes: both shoulders' roll pushes the body sideways while the hands carry it (peak at
  # the shift's end), N m.
  - name: shoulder_push_Nm
    lower: -30
    upper: 30
    initial: 0
    keys: {cycle.2.tau.RARM_JOINT2: 1, cycle.2.tau.LARM_JOINT2: 1}
  # Both hips' pitch as the thighs land (presses them onto the table, + or -), N m.
  - name: hip_press_Nm
    lower: -40
    upper: 40
    initial: 0
    keys: {cycle.3.tau.RLEG_JOINT2: 1, cycle.3.tau.LLEG_JOINT2: 1}
search:
  seed: 1
  stages:
    # ESCH: the better of ESCH and ISRES at this budget over three seeds (README, Motion generation).
    - {algorithm: esch, evaluations: 176, population: 16}   # 16 parents, 24 offspring a generation
    - {algorithm: sbplx, evaluations: 48}
