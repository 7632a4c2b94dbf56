# Experiment C (paper Fig. 8-9, Table I): sideways locomotion in a sitting posture. Every joint in
# CURRENT_TORQUE under dmc::OnlineSystem following a time-varying plan: the hand-made keyframe motion
# motions/sideways.yaml (4 cycles of 3 cm rightward: the thighs lift, move and land on the table -- the
# unsensed contacts take the impacts -- and the hands step after them), until the planner's plan replaces it.
# tools/experiments/sideways.py runs it at the planning friction, at +-40 % friction and with the contacts
# 50 ms early and late (controller.contact_timing_offset_s). The cycle feedback (sim/cycle_feedback.hpp)
# corrects each cycle's landing and hand steps by half the pelvis error the robot measures before it, by
# contact odometry (cycle_feedback_odometry). 0 is the paper's open-loop motion, robustness.py's baseline.
# Why half: chosen on the robustness suite's 20 draws and checked on 20 further ones (session 12; the README's
# robustness section has the table): the whole error (gain 1) over-corrects -- 112 % of the distance,
# worst 87 %, 9 draws rocking past 0.06 rad -- and 0.5 gives 105 % / 97.5 %, 1.2 cm of x drift, 3 rocking.
format: 1
robot: ../robots/dmc_jaxon/robot.yaml
duration: 22.0
metrics: {start_s: 1.0}
seed: 1
initial_posture: sitting
plan: {keyframes: ../motions/sideways.yaml}
scene:
  ground: true
  table: {top_center: [0.0, 0.0, 0.6], size: [0.8, 1.2, 0.1], mesh_edge_length: 0.01, layer_thickness: 0.02}
  robot_material: {stiffness: 1.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
  environment_material: {stiffness: 5.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
timing: {tick_rate: 40000, ticks_per_mechanical_step: 20, ticks_per_frame: 80, command_latency_ticks: 1}
actuators: {coulomb_friction: 2.0, viscous_friction: 1.0, adc_noise_counts: 0.5}
sensors: {force_noise_N: 1.0, moment_noise_Nm: 0.05, force_bias_N: 0.0, moment_bias_Nm: 0.0,
          accel_noise_mps2: 0.02, accel_bias_mps2: 0.05, gyro_noise_radps: 0.002, gyro_bias_radps: 0.002}
controller: {mode: torque, bandwidth_hz: 3.0, damping_ratio: 1.0, kp_max: 4000.0, kd_max: 200.0,
             stabilizer: true, friction: 0.5, fz_min: 5.0, zmp_height_contacts: [], cycle_feedback_gain: 0.5,
             cycle_feedback_odometry: true}
