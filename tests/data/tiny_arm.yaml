# Valid side file (docs/robot-description.md, format 1) for tiny_arm.urdf.
format: 1
urdf: tiny_arm.urdf
root_link: base
motors:
  small_motor:
    torque_constant: 0.03
    rotor_inertia: 2.0e-6
    resistance: 0.8
    inductance: 1.0e-4
    bus_voltage: 48.0
joints:
  joint1: {motor: small_motor, gear_ratio: 100}
  joint2: {motor: small_motor, gear_ratio: 120}
  joint3: {motor: small_motor, gear_ratio: 80}
force_sensors:
  wrist_fs: {link: link3, xyz: [0, 0, 0.24], rpy: [0, 0, 0]}
imus:
  base_imu: {link: base, xyz: [0, 0, 0.02], rpy: [0, 0, 0]}
contacts:
  # tool tip pushing on something above it: z points from the environment into the robot (down, -z of link3)
  tool_tip: {link: link3, xyz: [0, 0, 0.30], rpy: [3.141592653589793, 0, 0], size: [0.05, 0.05], sensor: wrist_fs}
contact_geometry:
  - {link: link3, radius: 0.02, xyz: [0, 0, 0.28]}
