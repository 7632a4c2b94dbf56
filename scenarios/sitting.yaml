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
  # mesh_edge_length (the resolution: faces of about twice it, 19.7 mm here, sim/plant.hpp) and
  # mesh_triangulation (diagonal: Simbody's split of each quad, the default; centroid: four triangles around
  # its centre, mirror symmetric) shape the table's mesh on plant.contact: mesh only.
  table: {top_center: [0.0, 0.0, 0.6], size: [0.8, 1.2, 0.1], mesh_edge_length: 0.01, layer_thickness: 0.02}
  robot_material: {stiffness: 1.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
  environment_material: {stiffness: 5.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
timing: {tick_rate: 40000, ticks_per_mechanical_step: 20, ticks_per_frame: 80, command_latency_ticks: 1}
# The plant's numerics: contact analytic (closed-form, sim/contact_force.hpp) or mesh (Simbody's tracker on a
# triangle mesh of the table, the previous path); the rotor-inertia factorization once per step or at every
# Runge-Kutta stage; integrator implicit_euler (semi-implicit Euler with the contact damping implicit, one
# evaluation a step: the default, sim/plant_implicit.cpp), ros2 (second-order Rosenbrock, implicit in the same
# terms, two), rk3 (Kutta's explicit third order, three: chatters on stiff friction behind light links) or
# semi_implicit_euler (explicit in the contact, one).
plant: {contact: analytic, armature_solve: step, integrator: implicit_euler}
actuators: {coulomb_friction: 2.0, viscous_friction: 1.0, adc_noise_counts: 0.5}
# Standard deviations: white noise per 500 Hz sample; biases drawn once per run from the seed.
sensors: {force_noise_N: 1.0, moment_noise_Nm: 0.05, force_bias_N: 0.0, moment_bias_Nm: 0.0,
          accel_noise_mps2: 0.02, accel_bias_mps2: 0.05, gyro_noise_radps: 0.002, gyro_bias_radps: 0.002}
# Every joint holds its initial angle in POSITION mode; P and D per joint for this bandwidth and damping
# ratio on the joint's own inertia (link + reflected rotor), capped at kp_max [A/rad] / kd_max [A/(rad/s)].
controller: {mode: position, bandwidth_hz: 8.0, damping_ratio: 0.8, kp_max: 4000.0, kd_max: 200.0}
