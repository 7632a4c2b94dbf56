# Side file (docs/robot-description.md, format 1) for the third-party JAXON model
# ../shared/models/jaxon/jaxon_jvrc.urdf (see its README.md; CC BY-SA 4.0). The URDF is NOT copied into
# this repository: only joint and link names and positions of sensors/contacts appear here.
#
# Motor constants and gear ratios: the model's README (from the rtmros_choreonoid VRML model). The finger
# and range-sensor motors are not documented there: finger_motor and range_motor are small motor types
# chosen here (gear ratio 100 on the fingers, 50 on the range sensor spin joint).
#
# Geometry estimates (the model ships no collision geometry; its meshes are absent):
#   * sole 0.1 m below the ankle-roll link origin (RLEG_LINK5 / LLEG_LINK5); foot about 0.22 x 0.13 m
#   * thigh (LINK2): hip pitch axis at the link origin, knee 0.38 m below; radius estimated 0.08 m
#     (hips are 0.2 m apart), so the back of the thigh is at x = -0.08
#   * hand (LINK7 = wrist pitch link carrying the gripper; finger joints 0.1725 m below the wrist pitch
#     axis): bottom of the hand (finger tips) estimated 0.3 m below the wrist pitch axis
#   * wrist F/T sensor estimated 0.05 m below the wrist pitch axis (the wrist flange); IMU at the BODY origin
format: 1
urdf: ../../../shared/models/jaxon/jaxon_jvrc.urdf
root_link: BODY
motors:
  maxon_200w:
    torque_constant: 0.0205
    rotor_inertia: 7.0e-6
    resistance: 0.2
    inductance: 5.0e-5
    bus_voltage: 80.0
  finger_motor:             # small gripper motor (assumed)
    torque_constant: 0.0138
    rotor_inertia: 1.2e-6
    resistance: 1.2
    inductance: 1.0e-4
    bus_voltage: 80.0
  range_motor:              # small motor spinning the range sensor (assumed)
    torque_constant: 0.0134
    rotor_inertia: 4.0e-7
    resistance: 2.5
    inductance: 1.5e-4
    bus_voltage: 80.0
joints:
  RLEG_JOINT0: {motor: maxon_200w, gear_ratio: 240}
  RLEG_JOINT1: {motor: maxon_200w, gear_ratio: 384}
  RLEG_JOINT2: {motor: maxon_200w, gear_ratio: 240}
  RLEG_JOINT3: {motor: maxon_200w, gear_ratio: 240}
  RLEG_JOINT4: {motor: maxon_200w, gear_ratio: 288}
  RLEG_JOINT5: {motor: maxon_200w, gear_ratio: 241.5}
  LLEG_JOINT0: {motor: maxon_200w, gear_ratio: 240}
  LLEG_JOINT1: {motor: maxon_200w, gear_ratio: 384}
  LLEG_JOINT2: {motor: maxon_200w, gear_ratio: 240}
  LLEG_JOINT3: {motor: maxon_200w, gear_ratio: 240}
  LLEG_JOINT4: {motor: maxon_200w, gear_ratio: 288}
  LLEG_JOINT5: {motor: maxon_200w, gear_ratio: 241.5}
  CHEST_JOINT0: {motor: maxon_200w, gear_ratio: 384}
  CHEST_JOINT1: {motor: maxon_200w, gear_ratio: 384}
  CHEST_JOINT2: {motor: maxon_200w, gear_ratio: 384}
  HEAD_JOINT0: {motor: maxon_200w, gear_ratio: 460.8}
  HEAD_JOINT1: {motor: maxon_200w, gear_ratio: 460.8}
  RANGE_JOINT: {motor: range_motor, gear_ratio: 50}
  RARM_JOINT0: {motor: maxon_200w, gear_ratio: 460.8}
  RARM_JOINT1: {motor: maxon_200w, gear_ratio: 460.8}
  RARM_JOINT2: {motor: maxon_200w, gear_ratio: 460.8}
  RARM_JOINT3: {motor: maxon_200w, gear_ratio: 460.8}
  RARM_JOINT4: {motor: maxon_200w, gear_ratio: 460.8}
  RARM_JOINT5: {motor: maxon_200w, gear_ratio: 460.8}
  RARM_JOINT6: {motor: maxon_200w, gear_ratio: 460.8}
  RARM_JOINT7: {motor: maxon_200w, gear_ratio: 463.68}
  RARM_F_JOINT0: {motor: finger_motor, gear_ratio: 100}
  RARM_F_JOINT1: {motor: finger_motor, gear_ratio: 100}
  LARM_JOINT0: {motor: maxon_200w, gear_ratio: 460.8}
  LARM_JOINT1: {motor: maxon_200w, gear_ratio: 460.8}
  LARM_JOINT2: {motor: maxon_200w, gear_ratio: 460.8}
  LARM_JOINT3: {motor: maxon_200w, gear_ratio: 460.8}
  LARM_JOINT4: {motor: maxon_200w, gear_ratio: 460.8}
  LARM_JOINT5: {motor: maxon_200w, gear_ratio: 460.8}
  LARM_JOINT6: {motor: maxon_200w, gear_ratio: 460.8}
  LARM_JOINT7: {motor: maxon_200w, gear_ratio: 463.68}
  LARM_F_JOINT0: {motor: finger_motor, gear_ratio: 100}
  LARM_F_JOINT1: {motor: finger_motor, gear_ratio: 100}
force_sensors:
  rfsensor: {link: RLEG_LINK5, xyz: [0, 0, -0.0825], rpy: [0, 0, 0]}
  lfsensor: {link: LLEG_LINK5, xyz: [0, 0, -0.0825], rpy: [0, 0, 0]}
  rhsensor: {link: RARM_LINK7, xyz: [0, 0, -0.05], rpy: [0, 0, 0]}
  lhsensor: {link: LARM_LINK7, xyz: [0, 0, -0.05], rpy: [0, 0, 0]}
imus:
  gsensor: {link: BODY, xyz: [0, 0, 0], rpy: [0, 0, 0]}
contacts:
  # z axis = contact normal from the environment into the robot
  rleg_sole: {link: RLEG_LINK5, xyz: [0, 0, -0.1], rpy: [0, 0, 0], size: [0.22, 0.13], sensor: rfsensor}
  lleg_sole: {link: LLEG_LINK5, xyz: [0, 0, -0.1], rpy: [0, 0, 0], size: [0.22, 0.13], sensor: lfsensor}
  # bottom of the hand (what presses on a seat / table top with the arm straight down)
  rarm_palm: {link: RARM_LINK7, xyz: [0, 0, -0.3], rpy: [0, 0, 0], size: [0.08, 0.08], sensor: rhsensor}
  larm_palm: {link: LARM_LINK7, xyz: [0, 0, -0.3], rpy: [0, 0, 0], size: [0.08, 0.08], sensor: lhsensor}
  # back of the thigh, from 4 cm past the hip axis to 7 cm before the knee (estimated, as on dmc_jaxon: the
  # meshes are absent; until session 18 it began 9 cm past the hip); rpy pitch +pi/2: contact z = +x of the thigh link, contact x =
  # down the thigh. Its width is what the thigh's line of contact spheres can carry: a centre of pressure
  # 1 cm either side.
  rleg_thigh_back: {link: RLEG_LINK2, xyz: [-0.08, 0, -0.175], rpy: [0, 1.5707963267948966, 0], size: [0.27, 0.02]}
  lleg_thigh_back: {link: LLEG_LINK2, xyz: [-0.08, 0, -0.175], rpy: [0, 1.5707963267948966, 0], size: [0.27, 0.02]}
  # the buttocks: the line between BODY's two seat spheres (below), on the table top when the thighs are
  # horizontal; z up (the top pushes up). Its x width is what two spheres in a line can carry (1 cm).
  # Only runs that plan it use it: motions/sideways_jaxon_jvrc.yaml, and the torque-controlled sitting and A
  # (tools/experiments/robots.yaml's contacts), where the buttocks carry about a quarter of the weight.
  pelvis_seat: {link: BODY, xyz: [-0.07, 0, -0.2025], rpy: [0, 0, 0], size: [0.02, 0.2]}
contact_geometry:
  # right sole: 4 corner spheres touching the sole plane
  - {link: RLEG_LINK5, radius: 0.02, xyz: [0.09, 0.045, -0.08]}
  - {link: RLEG_LINK5, radius: 0.02, xyz: [0.09, -0.045, -0.08]}
  - {link: RLEG_LINK5, radius: 0.02, xyz: [-0.09, 0.045, -0.08]}
  - {link: RLEG_LINK5, radius: 0.02, xyz: [-0.09, -0.045, -0.08]}
  # left sole
  - {link: LLEG_LINK5, radius: 0.02, xyz: [0.09, 0.045, -0.08]}
  - {link: LLEG_LINK5, radius: 0.02, xyz: [0.09, -0.045, -0.08]}
  - {link: LLEG_LINK5, radius: 0.02, xyz: [-0.09, 0.045, -0.08]}
  - {link: LLEG_LINK5, radius: 0.02, xyz: [-0.09, -0.045, -0.08]}
  # right palm: 4 spheres (r = 4 cm) whose bottoms span the 8 cm contact square at the bottom of the hand,
  # so the palm can carry a centre of pressure anywhere in it (as on dmc_jaxon; two spheres in a line let
  # the hand rock about it under torque control)
  - {link: RARM_LINK7, radius: 0.04, xyz: [0.04, 0.04, -0.26]}
  - {link: RARM_LINK7, radius: 0.04, xyz: [0.04, -0.04, -0.26]}
  - {link: RARM_LINK7, radius: 0.04, xyz: [-0.04, 0.04, -0.26]}
  - {link: RARM_LINK7, radius: 0.04, xyz: [-0.04, -0.04, -0.26]}
  # left palm
  - {link: LARM_LINK7, radius: 0.04, xyz: [0.04, 0.04, -0.26]}
  - {link: LARM_LINK7, radius: 0.04, xyz: [0.04, -0.04, -0.26]}
  - {link: LARM_LINK7, radius: 0.04, xyz: [-0.04, 0.04, -0.26]}
  - {link: LARM_LINK7, radius: 0.04, xyz: [-0.04, -0.04, -0.26]}
  # right thigh back: 4 spheres whose surfaces lie on the back of the thigh (x = -0.08)
  - {link: RLEG_LINK2, radius: 0.05, xyz: [-0.03, 0, -0.04]}
  - {link: RLEG_LINK2, radius: 0.05, xyz: [-0.03, 0, -0.13]}
  - {link: RLEG_LINK2, radius: 0.05, xyz: [-0.03, 0, -0.22]}
  - {link: RLEG_LINK2, radius: 0.05, xyz: [-0.03, 0, -0.31]}
  # left thigh back
  - {link: LLEG_LINK2, radius: 0.05, xyz: [-0.03, 0, -0.04]}
  - {link: LLEG_LINK2, radius: 0.05, xyz: [-0.03, 0, -0.13]}
  - {link: LLEG_LINK2, radius: 0.05, xyz: [-0.03, 0, -0.22]}
  - {link: LLEG_LINK2, radius: 0.05, xyz: [-0.03, 0, -0.31]}
  # buttocks on BODY: behind and below the hip pitch axes (z = -0.1225 in BODY); the sphere bottoms are at
  # the level of the thigh back surface when the thighs are horizontal (z = -0.2025; until session 18 the
  # centres were at -0.1275, which left the buttocks 1.5 cm above the top: the robot had to roll back
  # 0.15 rad to sit on them)
  - {link: BODY, radius: 0.06, xyz: [-0.07, -0.1, -0.1425]}
  - {link: BODY, radius: 0.06, xyz: [-0.07, 0.1, -0.1425]}
# Named postures (docs/robot-description.md). `sitting`: as on dmc_jaxon (the same joint names and chains):
# thighs horizontal, shanks hanging, the knee 3 cm beyond the table's front edge, the hands on the top, but
# the chest pitched 0.4 rad forward: upright, this model's centre of mass lies 2.7 cm behind the hip axes
# (dmc_jaxon's: 4.6 cm ahead), at the back of its seat, and the wrench distribution then puts 96 % of the
# weight on the hands; under torque control the thighs lift and the robot tips backwards off the table.
# The wrists pitch back by the same 0.4 rad so the palms stay level. The shoulder rolls abduct 0.45 rad:
# this URDF's roll range ends at 0.276 rad (its zero is outside it), so at 0 the roll sat on its limit and
# the first hand placement of a motion left the range.
postures:
  sitting:
    joints: {CHEST_JOINT1: 0.4, RARM_JOINT2: -0.45, LARM_JOINT2: 0.45, RLEG_JOINT2: -1.5707963267948966, RLEG_JOINT3: 1.5707963267948966,
             LLEG_JOINT2: -1.5707963267948966, LLEG_JOINT3: 1.5707963267948966}
    seat: [RLEG_LINK2, LLEG_LINK2]
    overhang_link: RLEG_LINK3
    hands:
      links: [RARM_LINK7, LARM_LINK7]
      joints: {RARM_JOINT1: 1, RARM_JOINT4: -2, RARM_JOINT7: [1, -0.4], LARM_JOINT1: 1, LARM_JOINT4: -2, LARM_JOINT7: [1, -0.4]}
      range: [0, 1.2]
