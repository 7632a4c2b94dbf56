# Sitting on the table as in the default scenario, but every joint in the firmware's CURRENT_TORQUE mode
# (paper eq. 7) under dmc::OnlineSystem: thigh wrenches estimated, ZMP measured from sensed + estimated
# wrenches, LIPM stabilizer, wrench distribution over hands and thighs, torques by inverse dynamics.
format: 1
robot: ../robots/dmc_jaxon/robot.yaml
duration: 10.0
# Statistics from 1 s on, after the landing transient.
metrics: {start_s: 1.0}
seed: 1
initial_posture: sitting
scene:
  ground: true
  table: {top_center: [0.0, 0.0, 0.6], size: [0.8, 1.2, 0.1], mesh_edge_length: 0.01, layer_thickness: 0.02}
  robot_material: {stiffness: 1.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
  environment_material: {stiffness: 5.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
timing: {tick_rate: 40000, ticks_per_mechanical_step: 20, ticks_per_frame: 80, command_latency_ticks: 1}
actuators: {coulomb_friction: 2.0, viscous_friction: 1.0, adc_noise_counts: 0.5}
sensors: {force_noise_N: 1.0, moment_noise_Nm: 0.05, force_bias_N: 0.0, moment_bias_Nm: 0.0,
          accel_noise_mps2: 0.02, accel_bias_mps2: 0.05, gyro_noise_radps: 0.002, gyro_bias_radps: 0.002}
# Low P/D (eq. 7): a 3 Hz, well-damped loop on each joint's own inertia; the torque feed-forward does the work.
controller: {mode: torque, bandwidth_hz: 3.0, damping_ratio: 1.0, kp_max: 4000.0, kd_max: 200.0,
             contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back], stabilizer: true,
             friction: 0.5, fz_min: 5.0, zmp_height_contacts: []}  # []: the paper's rule (the thighs)
