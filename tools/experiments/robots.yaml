# The robots the shared sitting experiments run on (issue 15; tools/experiments/robots.py) and what each
# needs of the scenarios besides its side file. The scenarios (sitting.yaml, sitting_torque.yaml,
# sitting_push.yaml) are written for the reference robot; another robot runs them with `robot:` set to its
# side file and the differences below, each with its reason -- never with different targets. `contacts`
# replaces the contacts the torque-controlled runs plan (controller.contacts); `sideways`
# gives the motion file experiment C runs (sitting_sideways.yaml's plan) and, in `set`, the robot's own scene
# for it (dmc-cosim --set KEY=VALUE edits, each with its reason); without it C is `not_run`.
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
    # B: impact.yaml's arms (dmc_jaxon's: the left arm straight out to the side, the wrist pitched so the
    # sensor plane faces forward), its upper arm turned 0.4 rad about its own axis (LARM_JOINT3): with this
    # robot's chest leaned 0.4 rad the plane faced 23 degrees off the horizontal (the strike wants at most 10),
    # level with the turn (its URDF's kinematics; the centre of mass moves 0.1 mm); the buttocks planned as
    # in its other torque-controlled runs
    impact:
      sensor: lhsensor
      set: ["initial_joints={LARM_JOINT1: 0.0, LARM_JOINT2: 1.5708, LARM_JOINT3: 0.4, LARM_JOINT4: 0.0, LARM_JOINT7: -1.4, RARM_JOINT1: -0.6, RARM_JOINT4: -0.9708, RARM_JOINT7: 0.0}",
            "controller.contacts=[rleg_thigh_back, lleg_thigh_back, pelvis_seat]"]
  - name: talos
    side_file: ../../robots/talos/robot.yaml
    requires: ../../../shared/models/talos/robots/talos_reduced.urdf
    # torso_2_link is TALOS's chest (above the torso pitch joint); the same point as on JAXON's chest link
    push: {link: torso_2_link, point: [0.15, 0, 0.25]}
    # C in its own scene. On the shared table the shuffle lifts the thighs and carries the robot on its
    # hands: 443 N per palm, where TALOS's shoulder roll and elbow (22.3 and 17.9 Nm) hold about 170 N in
    # this posture (its palms' max_normal_force is 80 N). With the table lowered to put its soles on the
    # ground and the shanks hanging straight down, the heels are about 15 cm ahead of the centre of mass: lifting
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
    # B: its own arm posture and struck sensor. JAXON's (the arm straight out to the side) trips TALOS's
    # shoulder roll (arm_left_2, 22.3 Nm) on overcurrent before the strike (session 19: 14 Nm mean, 17 Nm
    # peak holding it). Here the left upper arm hangs (roll 0.1 rad), turned a quarter turn about its axis
    # (arm_left_3), and the elbow bent 1.5 rad, so the forearm points straight out to the left, level (the
    # forearm's weight loads the shoulder roll and the elbow with about 4 Nm each); the forearm turned 0.35
    # rad (arm_left_5) so that the wrist sensor's -x faces forward, level against the torso's lean: the
    # weight strikes the wrist from the front, across the forearm, as it strikes dmc_jaxon's straight arm,
    # and the struck plane is the sensor's x face (outward [-1, 0, 0]). Struck end-on instead (the plane
    # facing left along the forearm), the arm cannot yield: 334 N under either control (session 21). The
    # right arm hangs, its forearm level in front (as dmc_jaxon's). Both wrists straight; URDF kinematics.
    # The gears' friction is TALOS's other runs' (2 N m coulomb, 1 N m s viscous): impact.yaml's 8 N m is a
    # few percent of JAXON's 472 N m joints, above TALOS's wrist ratings (3 to 6.6 N m).
    impact:
      sensor: wrist_left_ft
      set: ["initial_joints={arm_left_2_joint: 0.1, arm_left_3_joint: 1.5708, arm_left_4_joint: -1.5, arm_left_5_joint: 0.35, arm_left_6_joint: 0.0, arm_left_7_joint: 0.0, arm_right_2_joint: -0.1, arm_right_4_joint: -1.92, arm_right_6_joint: 0.0, arm_right_7_joint: 0.0}",
            "scene.sensor_planes=[{sensor: wrist_left_ft, radius: 1.0, outward: [-1.0, 0.0, 0.0]}]", "bodies.0.aim=wrist_left_ft",
            "actuators.coulomb_friction=2.0", "actuators.viscous_friction=1.0"]
