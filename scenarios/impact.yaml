# Experiment B (paper Fig. 6-7): a 15 kg padded weight on a 1 m string strikes the left hand's bare
# force-sensor plane (the hand is removed, as in the paper) at the lowest point of its swing. The robot
# sits on the table on the backs of its thighs; the left arm is held straight out to the side with the
# wrist turned so that the sensor plane faces forward (10 degrees off), the right forearm level in front.
#
# The posture and the pad set what any joint control can do: the weight meets the hand's apparent mass,
# 6.2 kg here with every joint free (links + the gears' reflected rotor inertia; 21.7 kg with the forearm
# held level in front), and the joints' compliance only acts if the strike lasts long enough for the arm to
# move (a pad of 5e4 Pa: about 0.15 s). README, experiment B, has the measured sensitivity to both.
#
# This file is the current-based torque-control run (every joint CURRENT_TORQUE under dmc::OnlineSystem,
# low P/D). The compliance-control baseline runs from the same file and the same initial state with
#   dmc-cosim scenarios/impact.yaml --set controller.mode=compliance --set controller.bandwidth_hz=20
#             --set controller.damping_ratio=0.7
# (stiff POSITION joints, damping control on the hands at 500 Hz, the struck hand held at zero force), and
# with gear-friction compensation in the firmware with --set controller.friction_compensation=true.
# tools/experiments/impact.py runs all three over several release heights.
format: 1
robot: ../robots/dmc_jaxon/robot.yaml
duration: 3.0
metrics: {start_s: 1.0}
seed: 1
initial_posture: sitting
# Left arm: straight (shoulder pitch and elbow 0), abducted 90 degrees, wrist pitched 80 degrees (its limit:
# 1.4 rad) so that the sensor plane faces forward. Right arm: upper arm 34 degrees forward, forearm level.
initial_joints: {LARM_JOINT1: 0.0, LARM_JOINT2: 1.5708, LARM_JOINT4: 0.0, LARM_JOINT7: -1.4,
                 RARM_JOINT1: -0.6, RARM_JOINT4: -0.9708, RARM_JOINT7: 0.0}
scene:
  ground: true
  table: {top_center: [0.0, 0.0, 0.6], size: [0.8, 1.2, 0.1], mesh_edge_length: 0.01, layer_thickness: 0.02}
  robot_material: {stiffness: 1.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
  environment_material: {stiffness: 5.0e7, dissipation: 1.0, static_friction: 0.8, dynamic_friction: 0.6, viscous_friction: 0.0}
  sensor_planes: [{sensor: lhsensor, radius: 1.0}]
bodies:
  # Released at 1.5 s (after the landing transient) from 0.6 rad: 17.5 cm above the strike, 1.85 m/s at it.
  - {name: weight, type: pendulum, mass: 15.0, radius: 0.1, aim: lhsensor, length: 1.0, release_angle: 0.6,
     release_time: 1.5,
     # A padded (sandbag-like), smooth weight: and slippery, because a string cannot pull the weight down --
     # the pin's rigid rod would otherwise hold the hand through friction.
     material: {stiffness: 5.0e4, dissipation: 0.5, static_friction: 0.05, dynamic_friction: 0.05, viscous_friction: 0.0}}
timing: {tick_rate: 40000, ticks_per_mechanical_step: 20, ticks_per_frame: 80, command_latency_ticks: 1}
# Gear friction of a harmonic drive at JAXON's 460:1 (a few percent of the 472 Nm rating): the loss the
# paper names as what limits torque control's absorption, and what the friction compensation takes back.
actuators: {coulomb_friction: 8.0, viscous_friction: 4.0, adc_noise_counts: 0.5, friction_comp_fraction: 0.8}
sensors: {force_noise_N: 1.0, moment_noise_Nm: 0.05, force_bias_N: 0.0, moment_bias_Nm: 0.0,
          accel_noise_mps2: 0.02, accel_bias_mps2: 0.05, gyro_noise_radps: 0.002, gyro_bias_radps: 0.002}
# "P gain and D gain set small enough to absorb impact force" (paper III-D): 1.5 Hz, damping ratio 0.5.
controller: {mode: torque, bandwidth_hz: 1.5, damping_ratio: 0.5, kp_max: 4000.0, kd_max: 200.0,
             contacts: [rleg_thigh_back, lleg_thigh_back], free_contacts: [larm_palm],
             stabilizer: true, friction: 0.5, fz_min: 5.0, zmp_height_contacts: []}
