# The robots the shared sitting experiments run on (issue 15; tools/experiments/robots.py) and what each
# needs of the scenarios besides its side file. The scenarios (sitting.yaml, sitting_torque.yaml,
# sitting_push.yaml) are written for the reference robot; another robot runs them with `robot:` set to its
# side file and the differences below, each with its reason -- never with different targets.
# Paths are relative to this file.
format: 1
reference_robot: dmc_jaxon  # sitting_push.yaml's pushes are sized for it: each robot's scale by mass ratio
robots:
  - name: dmc_jaxon
    side_file: ../../robots/dmc_jaxon/robot.yaml
    # the pushed link and point of sitting_push.yaml: the front of the upper chest
    push: {link: CHEST_LINK2, point: [0.15, 0, 0.25]}
  - name: jaxon_jvrc
    side_file: ../../robots/jaxon_jvrc/robot.yaml
    requires: ../../../shared/models/jaxon/jaxon_jvrc.urdf  # skipped (and said so) when absent
    push: {link: CHEST_LINK2, point: [0.15, 0, 0.25]}  # the same chain and link names as dmc_jaxon
    not_run:
      B: >-
        impact.yaml's arm posture (initial_joints) is dmc_jaxon's: on this robot's sitting posture (chest
        leaned 0.4 rad) the struck wrist sensor faces 23 degrees off the horizontal (the strike needs at most
        10), and the arm postures that level it move the CoM behind the thighs (static plan infeasible with
        the thighs alone); it needs its own arm posture
      C: >-
        motions/sideways.yaml is made for dmc_jaxon. On this robot the sitting posture holds the shoulder
        roll at its lower limit (LARM_JOINT2 0.2762 rad: the URDF's zero is outside the range), so the first
        hand placement leaves the range at t = 4 ms. With the roll moved off the limit (0.35 rad, tried) the
        motion runs but the robot rocks back onto its buttocks in the setup and falls off the table at 4 s:
        its centre of mass sits 7 cm behind its thighs' first sphere and the hands carry 62 % of the weight
        (800 of 1292 N), so lifting a hand tips it. It needs its own seat (further back on the thighs) and
        motion
  - name: talos
    side_file: ../../robots/talos/robot.yaml
    requires: ../../../shared/models/talos/robots/talos_reduced.urdf
    # torso_2_link is TALOS's chest (above the torso pitch joint); the same point as on JAXON's chest link
    push: {link: torso_2_link, point: [0.15, 0, 0.25]}
    not_run:
      B: >-
        impact.yaml's arm posture and struck sensor are JAXON's (LARM_JOINT*, lhsensor). Tried: TALOS's left
        arm straight and abducted 90 degrees with wrist_left_ft struck (its plane faces within 10 degrees of
        the pendulum): the shoulder roll (arm_left_2, 22.3 Nm) trips on overcurrent holding the straight arm
        (14 Nm mean, 17 Nm peak at the start) before the strike. It needs an arm posture its shoulder holds
      C: >-
        the shuffle lifts the thighs and carries the robot on its hands: 443 N per palm, where TALOS's
        shoulder roll and elbow (22.3 and 17.9 Nm) hold about 170 N in this posture (its palms'
        max_normal_force is 80 N). The scene must change for it (e.g. the feet on the ground sharing the
        load) with a motion of its own
