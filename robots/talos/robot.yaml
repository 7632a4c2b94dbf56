# Side file (docs/robot-description.md, format 1) for the third-party TALOS model
# ../shared/models/talos/robots/talos_reduced.urdf (PAL Robotics via example-robot-data 6.0.0, Apache-2.0; see
# its README.md). The URDF is NOT copied into this repository: only link and joint names and positions of
# sensors and contacts appear here. Made with `dmc-model init` (docs/robot-description.md, "Bringing up a new
# robot"), then filled in.
#
# Motor data. The URDF has none (its <transmission>s say reduction 1.0). Sources:
#   [paper] O. Stasse et al., "TALOS: A new humanoid research platform targeted for industrial applications",
#           Humanoids 2017 (hal-01485519): joint torque sensors, encoders on the motor and the joint sides,
#           "powerful motors", 6 kg held with an outstretched arm; it gives no motor constants or ratios.
#   [urdf]  talos_reduced.urdf: joint effort and velocity limits (legs 100-300 Nm, torso 78 Nm, shoulders
#           44.6/22.3 Nm, elbow 17.9 Nm, wrists 3-6.6 Nm, head 4-8 Nm, grippers 1 Nm).
# Everything else is an ASSUMPTION, chosen so that the URDF's effort limit is reached below ~30 A:
#   * gear_ratio 100 on every joint: a harmonic-drive ratio (assumption: TALOS uses harmonic drives of the
#     common 100:1 ratio; not verified);
#   * three motor classes by the joints' effort limits, each a generic brushless motor of that size on a
#     48 V bus (assumption: values typical of frameless BLDC motors, not TALOS datasheets).
#
# Geometry estimates: bounding boxes of the collision meshes (../shared/models/talos/meshes/, STL) placed by
# the URDF's <collision> origins, in the link frames:
#   * foot (leg_*_6_link, ankle_X_collision.stl): x -0.116 .. 0.105, y -0.067 .. 0.067, bottom z -0.107 =
#     the *_sole_link frame (leg_*_sole_fix_joint): sole rectangle 0.22 x 0.13 centred at x -0.0055;
#   * thigh (leg_*_3_link, hip_y_collision.stl): back at x -0.064; hip pitch axis at z 0, knee 0.38 below;
#   * hand: a gripper (gripper_*_base_link, parallel to arm_*_7_link, 0.0925 below it); its fingertips reach
#     about 0.15 below the gripper base (inner links 0.056 + 0.066 below it, fingertips 0.03 below theirs):
#     the "palm" contact is the bottom of the closed gripper, 0.06 x 0.06;
#   * pelvis (base_link, base_link_collision.STL): x -0.198 .. 0.111, bottom z -0.185; hip joints at
#     (-0.02, +-0.085, -0.271).
format: 1
urdf: ../../../shared/models/talos/robots/talos_reduced.urdf
root_link: base_link
packages:                   # package://example-robot-data/robots/talos_data/... (the meshes) -> the shared folder
  example-robot-data/robots/talos_data: ../../../shared/models/talos
motors:
  talos_leg_motor:          # legs (100-300 Nm); assumption: 300 Nm / (0.1 Nm/A x 100) = 30 A at the knee
    torque_constant: 0.1    # assumption
    rotor_inertia: 4.0e-5   # assumption (reflected: 100^2 x 4e-5 = 0.4 kg m^2)
    resistance: 0.3         # assumption
    inductance: 2.0e-4      # assumption
    bus_voltage: 48.0       # assumption
  talos_arm_motor:          # torso, shoulders, elbows (17.9-78 Nm); assumption
    torque_constant: 0.05   # assumption: 78 Nm / (0.05 x 100) = 15.6 A
    rotor_inertia: 1.5e-5   # assumption
    resistance: 0.8         # assumption
    inductance: 3.0e-4      # assumption
    bus_voltage: 48.0       # assumption
  talos_small_motor:        # wrists, head, grippers (1-8 Nm); assumption
    torque_constant: 0.02   # assumption: 8 Nm / (0.02 x 100) = 4 A
    rotor_inertia: 3.0e-6   # assumption
    resistance: 2.0         # assumption
    inductance: 5.0e-4      # assumption
    bus_voltage: 48.0       # assumption
joints:                     # every moving joint; gear_ratio 100: assumption (see above)
  torso_1_joint: {motor: talos_arm_motor, gear_ratio: 100}
  torso_2_joint: {motor: talos_arm_motor, gear_ratio: 100}
  head_1_joint: {motor: talos_small_motor, gear_ratio: 100}
  head_2_joint: {motor: talos_small_motor, gear_ratio: 100}
  arm_left_1_joint: {motor: talos_arm_motor, gear_ratio: 100}
  arm_left_2_joint: {motor: talos_arm_motor, gear_ratio: 100}
  arm_left_3_joint: {motor: talos_arm_motor, gear_ratio: 100}
  arm_left_4_joint: {motor: talos_arm_motor, gear_ratio: 100}
  arm_left_5_joint: {motor: talos_small_motor, gear_ratio: 100}
  arm_left_6_joint: {motor: talos_small_motor, gear_ratio: 100}
  arm_left_7_joint: {motor: talos_small_motor, gear_ratio: 100}
  gripper_left_joint: {motor: talos_small_motor, gear_ratio: 100}
  arm_right_1_joint: {motor: talos_arm_motor, gear_ratio: 100}
  arm_right_2_joint: {motor: talos_arm_motor, gear_ratio: 100}
  arm_right_3_joint: {motor: talos_arm_motor, gear_ratio: 100}
  arm_right_4_joint: {motor: talos_arm_motor, gear_ratio: 100}
  arm_right_5_joint: {motor: talos_small_motor, gear_ratio: 100}
  arm_right_6_joint: {motor: talos_small_motor, gear_ratio: 100}
  arm_right_7_joint: {motor: talos_small_motor, gear_ratio: 100}
  gripper_right_joint: {motor: talos_small_motor, gear_ratio: 100}
  leg_left_1_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_left_2_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_left_3_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_left_4_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_left_5_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_left_6_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_right_1_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_right_2_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_right_3_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_right_4_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_right_5_joint: {motor: talos_leg_motor, gear_ratio: 100}
  leg_right_6_joint: {motor: talos_leg_motor, gear_ratio: 100}
force_sensors:
  # ankles: at the ankle-roll joint origin (leg_*_6_link; the model's README places the ankle F/T sensors on
  # that side; assumption: at the joint origin); wrists: the URDF's F/T links
  rleg_ft: {link: leg_right_6_link, xyz: [0, 0, 0], rpy: [0, 0, 0]}
  lleg_ft: {link: leg_left_6_link, xyz: [0, 0, 0], rpy: [0, 0, 0]}
  wrist_right_ft: {link: wrist_right_ft_link, xyz: [0, 0, 0], rpy: [0, 0, 0]}
  wrist_left_ft: {link: wrist_left_ft_link, xyz: [0, 0, 0], rpy: [0, 0, 0]}
imus:
  # in the base, as on the real robot (the URDF's imu_link sits on torso_2_link; its Gazebo comment says it is
  # meant to be reparented to the pelvis)
  imu: {link: base_link, xyz: [0, 0, 0], rpy: [0, 0, 0]}
contacts:
  # z axis = contact normal from the environment into the robot; the same names as dmc_jaxon and jaxon_jvrc
  rleg_sole: {link: right_sole_link, xyz: [-0.0055, 0, 0], rpy: [0, 0, 0], size: [0.22, 0.13], sensor: rleg_ft}
  lleg_sole: {link: left_sole_link, xyz: [-0.0055, 0, 0], rpy: [0, 0, 0], size: [0.22, 0.13], sensor: lleg_ft}
  # bottom of the closed gripper (what presses on a seat / table top with the arm straight down)
  # max_normal_force: what the distribution may ask of an arm. In the sitting posture the shoulder roll
  # (arm_*_2, 22.3 Nm in the URDF) and the elbow (17.9 Nm) hold about 170 N of palm force against their
  # own arm's gravity (dmc's Jacobian and gravity torques at that posture); 80 N leaves half of it for the
  # touchdown, the friction forces and the arm's own motion. Without a cap the static plan gives each palm
  # a quarter of the weight (221 N), the shoulders trip on overcurrent and the wrists on encoder jumps at
  # touchdown.
  rarm_palm: {link: gripper_right_base_link, xyz: [0, 0, -0.15], rpy: [0, 0, 0], size: [0.06, 0.06], sensor: wrist_right_ft, max_normal_force: 80}
  larm_palm: {link: gripper_left_base_link, xyz: [0, 0, -0.15], rpy: [0, 0, 0], size: [0.06, 0.06], sensor: wrist_left_ft, max_normal_force: 80}
  # back of the thigh, from near the hip to near the knee; rpy pitch +pi/2: contact z = +x of the thigh link,
  # contact x = down the thigh. Its length spans the centres of the thigh's four spheres (0.04 .. 0.31 below
  # the hip axis: the mesh's flat back runs from the hip axis to the knee); its width is what a line of
  # spheres can carry: a centre of pressure 1 cm either side.
  rleg_thigh_back: {link: leg_right_3_link, xyz: [-0.064, 0, -0.175], rpy: [0, 1.5707963267948966, 0], size: [0.27, 0.02]}
  lleg_thigh_back: {link: leg_left_3_link, xyz: [-0.064, 0, -0.175], rpy: [0, 1.5707963267948966, 0], size: [0.27, 0.02]}
contact_geometry:
  # right sole: 4 spheres touching the sole plane (z = 0 of the sole link) at the corners of the contact
  # rectangle (rleg_sole), so that the support the distribution plans is the one the plant gives
  - {link: right_sole_link, radius: 0.02, xyz: [0.1045, 0.065, 0.02]}
  - {link: right_sole_link, radius: 0.02, xyz: [0.1045, -0.065, 0.02]}
  - {link: right_sole_link, radius: 0.02, xyz: [-0.1155, 0.065, 0.02]}
  - {link: right_sole_link, radius: 0.02, xyz: [-0.1155, -0.065, 0.02]}
  # left sole
  - {link: left_sole_link, radius: 0.02, xyz: [0.1045, 0.065, 0.02]}
  - {link: left_sole_link, radius: 0.02, xyz: [0.1045, -0.065, 0.02]}
  - {link: left_sole_link, radius: 0.02, xyz: [-0.1155, 0.065, 0.02]}
  - {link: left_sole_link, radius: 0.02, xyz: [-0.1155, -0.065, 0.02]}
  # right gripper: 4 spheres (r = 3 cm) whose bottoms span the 6 cm palm square at z -0.15, so the palm
  # can carry a centre of pressure anywhere in it (two spheres in a line let the hand rock about it under
  # torque control, as the shared JAXON's did)
  - {link: gripper_right_base_link, radius: 0.03, xyz: [0.03, 0.03, -0.12]}
  - {link: gripper_right_base_link, radius: 0.03, xyz: [0.03, -0.03, -0.12]}
  - {link: gripper_right_base_link, radius: 0.03, xyz: [-0.03, 0.03, -0.12]}
  - {link: gripper_right_base_link, radius: 0.03, xyz: [-0.03, -0.03, -0.12]}
  # left gripper
  - {link: gripper_left_base_link, radius: 0.03, xyz: [0.03, 0.03, -0.12]}
  - {link: gripper_left_base_link, radius: 0.03, xyz: [0.03, -0.03, -0.12]}
  - {link: gripper_left_base_link, radius: 0.03, xyz: [-0.03, 0.03, -0.12]}
  - {link: gripper_left_base_link, radius: 0.03, xyz: [-0.03, -0.03, -0.12]}
  # right thigh back: 4 spheres whose surfaces lie on the back of the thigh (x = -0.064)
  - {link: leg_right_3_link, radius: 0.05, xyz: [-0.014, 0, -0.04]}
  - {link: leg_right_3_link, radius: 0.05, xyz: [-0.014, 0, -0.13]}
  - {link: leg_right_3_link, radius: 0.05, xyz: [-0.014, 0, -0.22]}
  - {link: leg_right_3_link, radius: 0.05, xyz: [-0.014, 0, -0.31]}
  # left thigh back
  - {link: leg_left_3_link, radius: 0.05, xyz: [-0.014, 0, -0.04]}
  - {link: leg_left_3_link, radius: 0.05, xyz: [-0.014, 0, -0.13]}
  - {link: leg_left_3_link, radius: 0.05, xyz: [-0.014, 0, -0.22]}
  - {link: leg_left_3_link, radius: 0.05, xyz: [-0.014, 0, -0.31]}
  # buttocks on base_link: behind the hip joints; sphere bottoms 1.5 cm above the thigh backs when the thighs
  # are horizontal (hip axis z -0.271, thigh back 0.064 below it: z -0.335): the robot sits on the backs of
  # its thighs, as in the paper, and the buttocks catch it only if it rolls backwards
  - {link: base_link, radius: 0.06, xyz: [-0.09, -0.085, -0.26]}
  - {link: base_link, radius: 0.06, xyz: [-0.09, 0.085, -0.26]}
# Named postures (docs/robot-description.md). `sitting`: on a table's front edge, thighs horizontal (hip
# pitch leg_*_3 -pi/2), shanks hanging (knee leg_*_4 +pi/2), the knee 3 cm beyond the edge, and:
# * the torso leaned 0.35 rad forward (torso_2, pitch): upright, TALOS's heavy pelvis (its CoM 8 cm behind
#   the base origin) puts the robot's CoM 1 cm behind the thighs' rear spheres, so it rolled back onto its
#   buttocks; leaned, the CoM is 6 cm inside the thighs' contact;
# * the hands on the top beside the thighs. TALOS has no shoulder pitch at its zero posture (arm_*_1 turns
#   about the vertical) and its arm hanging straight ends 9 cm below the top, so the hands reach it by
#   abducting the arm (arm_*_2, roll, outward), bending the elbow (arm_*_4 = -1.05 s) and levelling the
#   gripper with the wrist's roll and pitch (arm_*_6, arm_*_7, within their limits); s by bisection. The
#   coefficients were solved so that the gripper's bottom is level (normal within 0.02 of vertical) at the
#   top: the grippers land 0.5 m to either side of the pelvis, 25 cm ahead of it.
postures:
  sitting:
    joints: {torso_2_joint: 0.35,
             leg_right_3_joint: -1.5707963267948966, leg_right_4_joint: 1.5707963267948966,
             leg_left_3_joint: -1.5707963267948966, leg_left_4_joint: 1.5707963267948966}
    seat: [leg_right_3_link, leg_left_3_link]
    overhang_link: leg_right_4_link
    hands:
      links: [gripper_right_base_link, gripper_left_base_link]
      joints: {arm_right_2_joint: -0.5, arm_right_4_joint: -1.05, arm_right_6_joint: 0.58, arm_right_7_joint: 0.58,
               arm_left_2_joint: 0.5, arm_left_4_joint: -1.05, arm_left_6_joint: -0.58, arm_left_7_joint: 0.58}
      range: [0, 1.3]
  # sitting_feet_down: experiment C's posture on TALOS (tools/experiments/robots.yaml says why), on a table
  # whose top is low enough for the soles to stand on the ground (0.2612 m: with the seat's lowest sphere 1 mm
  # above the top, the soles' spheres start 0.5 mm above the ground):
  # * the feet tucked back under the knees (knee leg_*_4 pi/2 + 0.8, ankle pitch leg_*_5 -0.8 keeps the
  #   soles level), so that the heels' contact spheres come 5.9 cm behind the centre of mass and the feet
  #   can carry it when the seat lifts; hanging straight down, the heels are about 15 cm ahead of it;
  # * the knees 17.5 cm beyond a 2 cm top's edge (overhang): the shank's back (the knee collision mesh, 6
  #   cm behind the shank's axis) tilted 0.8 rad back then clears the top's front edge; the thighs' spheres
  #   at 0.04 and 0.13 below the hip axis rest on the top, the ones at 0.22 and 0.31 are past the edge (the
  #   contacts *_thigh_back still span all four: see motions/sideways_talos.yaml);
  # * both feet 6 cm to the right (-y) of where they would stand (hip roll leg_*_2 -0.27, ankle roll
  #   leg_*_6 +0.27 levels the soles; the soles rise 8 mm, which the table height includes): experiment C
  #   moves the seat 12 cm right over its standing feet, which therefore end 6 cm to the left, and the hip
  #   roll stays within -0.27 .. +0.27 of its +-0.52 rad range.
  sitting_feet_down:
    joints: {torso_2_joint: 0.35,
             leg_right_2_joint: -0.27, leg_right_3_joint: -1.5707963267948966, leg_right_4_joint: 2.3707963267948966,
             leg_right_5_joint: -0.8, leg_right_6_joint: 0.27,
             leg_left_2_joint: -0.27, leg_left_3_joint: -1.5707963267948966, leg_left_4_joint: 2.3707963267948966,
             leg_left_5_joint: -0.8, leg_left_6_joint: 0.27}
    seat: [leg_right_3_link, leg_left_3_link]
    overhang_link: leg_right_4_link
    overhang: 0.175
    hands:
      links: [gripper_right_base_link, gripper_left_base_link]
      joints: {arm_right_2_joint: -0.5, arm_right_4_joint: -1.05, arm_right_6_joint: 0.58, arm_right_7_joint: 0.58,
               arm_left_2_joint: 0.5, arm_left_4_joint: -1.05, arm_left_6_joint: -0.58, arm_left_7_joint: 0.58}
      range: [0, 1.3]
