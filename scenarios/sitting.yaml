# Default scenario: the robot sits on the front edge of a table (hands beside the thighs, backs of the
# thighs and pelvis on the top, feet hanging free) and holds its posture with every joint in the
# firmware's POSITION mode for 10 s.
format: 1
robot: ../robots/dmc_jaxon/robot.yaml   # relative to this file
duration: 10.0                          # s
seed: 1
initial_posture: sitting
scene:
  ground: true
  table: {top_center: [0.0, 0.0, 0.6], size: [0.8, 1.2, 0.1], mesh_edge_length: 0.01, layer_thickness: 0.02}
  robot_material: {stiffness: 5.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
  environment_material: {stiffness: 5.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
timing: {tick_rate: 40000, ticks_per_mechanical_step: 20, ticks_per_frame: 80, command_latency_ticks: 1}
actuators: {coulomb_friction: 2.0, viscous_friction: 1.0, adc_noise_counts: 0.5}
controller: {mode: position, kp: 2000.0, kd: 40.0}   # A/rad, A/(rad/s)
