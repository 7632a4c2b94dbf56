# The robots the shared sitting experiments run on (issue 15; tools/experiments/robots.py) and what each
# needs of the scenarios besides its side file. The scenarios (sitting.yaml, sitting_torque.yaml,
# sitting_push.yaml) are written for the reference robot; another robot runs them with `robot:` set to its
# side file and the differences below, each with its reason -- never with different targets. `contacts`
# replaces the contacts the torque-controlled runs plan (controller.contacts); `sideways`
# gives the motion file experiment C runs (sitting_sideways.yaml's plan); without it C is `not_run`.
# Paths are relative to this file.
format: 1
reference_robot: dmc_jaxon  # sitting_push.yaml's pushes are sized for it: each robot's scale by mass ratio
robots:
  - name: dmc_jaxon
    side_file: ../../robots/dmc_jaxon/robot.yaml
    # the pushed link and point of sitting_push.yaml: the front of the upper chest
    push: {link: CHEST_LINK2, point: [0.15, 0, 0.25]}
    sideways: {motion: ../../motions/sideways.yaml}  # experiment C's motion (sideways.py runs its cases)
  - name: jaxon_jvrc
    side_file: ../../robots/jaxon_jvrc/robot.yaml
    requires: ../../../shared/models/jaxon/jaxon_jvrc.urdf  # skipped (and said so) when absent
    push: {link: CHEST_LINK2, point: [0.15, 0, 0.25]}  # the same chain and link names as dmc_jaxon
    # the torque-controlled sitting and A plan the buttocks too: this model's centre of mass sits at its
    # thighs' rearmost support, so its buttocks carry load (about a quarter of the weight) whatever the plan
    # says; planned on palms and thighs alone, the thighs' estimate took the buttocks' load (5.0 % of the
    # weight RMS, against 1.3 % with them planned; session 18, before the gyro's second filter stage)
    contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back, pelvis_seat]
    # its own C (the motion file says why): the buttocks planned as a contact, the hands 5 cm forward.
    # motions/sideways.yaml as it is leaves the shoulder roll's range at once (this URDF's zero is outside
    # it), and with the roll off its limit it rolls back onto its buttocks and falls off the table at 4 s.
    sideways: {motion: ../../motions/sideways_jaxon_jvrc.yaml}
    not_run:
      B: >-
        impact.yaml's arm posture (initial_joints) is dmc_jaxon's: on this robot's sitting posture (chest
        leaned 0.4 rad) the struck wrist sensor faces 23 degrees off the horizontal (the strike needs at most
        10), and the arm postures that level it move the CoM behind the thighs (static plan infeasible with
        the thighs alone); it needs its own arm posture
  - name: talos
    side_file: ../../robots/talos/robot.yaml
    requires: ../../../shared/models/talos/robots/talos_reduced.urdf
    # torso_2_link is TALOS's chest (above the torso pitch joint); the same point as on JAXON's chest link
    push: {link: torso_2_link, point: [0.15, 0, 0.25]}
    # C in its own scene. On the shared table the shuffle lifts the thighs and carries the robot on its
    # hands: 443 N per palm, where TALOS's shoulder roll and elbow (22.3 and 17.9 Nm) hold about 170 N in
    # this posture (its palms' max_normal_force is 80 N). With the table lowered to put its soles on the
    # ground and the shanks hanging straight down, the heels are 16 cm ahead of the centre of mass: lifting
    # the seat would need a sit-to-stand lean beyond the hip pitch's range (pelvis pitched 0.5 rad, torso
    # 0.785: still 5.6 cm short; session 21, the URDF's kinematics). So its own scene: a 2 cm table top at
    # 0.2612 m, on which the posture sitting_feet_down (robots/talos/robot.yaml) sits with the knees 17.5 cm
    # beyond the edge, the feet tucked back under them (the heels' contact spheres 5.9 cm behind the centre
    # of mass) and standing on the ground; the motion carries the robot on its feet and hands while the seat
    # is up (motions/sideways_talos.yaml, which says why the feet never step).
    sideways:
      motion: ../../motions/sideways_talos.yaml
      set: ["initial_posture=sitting_feet_down", "scene.table.top_center=[0.0, 0.0, 0.2612]",
            "scene.table.size=[0.8, 1.2, 0.02]"]
    not_run:
      B: >-
        impact.yaml's arm posture and struck sensor are JAXON's (LARM_JOINT*, lhsensor). Tried: TALOS's left
        arm straight and abducted 90 degrees with wrist_left_ft struck (its plane faces within 10 degrees of
        the pendulum): the shoulder roll (arm_left_2, 22.3 Nm) trips on overcurrent holding the straight arm
        (14 Nm mean, 17 Nm peak at the start) before the strike. It needs an arm posture its shoulder holds
