# A realistic error budget for a JAXON-class robot (about 120 kg, harmonic-drive joints with absolute encoders,
# 6-axis strain-gauge F/T sensors at the wrists and ankles, a MEMS IMU in the pelvis), as a scenario fragment:
# tools/experiments/robustness.py applies each entry alone and 20 seeded draws of all of them at once.
# plant_errors.budget values are bounds (each link, joint, sensor or axis drawn uniform within +-bound);
# sensors: values are standard deviations of the constant biases (drawn once per run from the scenario seed).
# Each number with its reason. Contact friction (+-40 %) and contact timing (+-50 ms) are experiment C's own
# cases (tools/experiments/sideways.py).
plant_errors:
  budget:
    mass_scale: 0.05          # CAD vs weighed links: cables, grease, fasteners and covers are not in CAD (3-8 % per link)
    com_offset_m: 0.01        # the same missing parts move a link's centre of mass by up to about 1 cm
    inertia_scale: 0.10       # composite links' CAD inertias, +-10 %
    joint_offset_rad: 0.005   # absolute-encoder zeros calibrated with a jig to about 0.3 degrees
    friction_scale: 0.3       # harmonic-drive friction changes by about 30 % between a cold and a warm gear
    ft_gain: 0.02             # F/T calibration matrices: 1-2 % of full scale per axis
    imu_tilt_rad: 0.01        # the IMU board's mounting on the pelvis, about 0.6 degrees
    table_offset_m: [0.01, 0.01, 0.01]  # the table located by hand or by vision, +-1 cm
  # Harmonic drives are springs between rotor and link: a size 25-32 gear's catalogue stiffness in its
  # low-torque region (K1) is about 3e4-7e4 N m/rad; 3e4, the soft end, with little damping (a damping
  # ratio of about 0.04 against the reflected rotor). On the hips, knees, waist, shoulders and elbows; the
  # ankles, wrists and neck stay rigid: their light distal links would ring above what the 0.5 ms
  # mechanical step resolves (the co-simulation refuses them, see README "Plant errors").
  joints:
    RLEG_JOINT0: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    RLEG_JOINT1: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    RLEG_JOINT2: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    RLEG_JOINT3: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    LLEG_JOINT0: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    LLEG_JOINT1: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    LLEG_JOINT2: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    LLEG_JOINT3: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    CHEST_JOINT0: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    CHEST_JOINT1: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    CHEST_JOINT2: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    RARM_JOINT0: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    RARM_JOINT1: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    RARM_JOINT2: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    RARM_JOINT3: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    LARM_JOINT0: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    LARM_JOINT1: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    LARM_JOINT2: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
    LARM_JOINT3: {stiffness_Nm_per_rad: 3.0e+4, damping_Nms_per_rad: 10}
  drift:
    ft_force_N_per_sqrt_s: 0.15     # strain-gauge thermal drift: about 1 N per minute after the start-up calibration
    ft_moment_Nm_per_sqrt_s: 0.01   # the same for the moments (0.1 N m per minute)
    accel_bias_mps2_per_sqrt_s: 0.001   # MEMS accelerometer bias instability
    gyro_bias_radps_per_sqrt_s: 0.0001  # MEMS gyro bias instability (a 10 deg/h class gyro)
  bus:
    command_loss: 0.001       # an EtherCAT-class bus near motor drives: about one frame in a thousand lost
    state_loss: 0.001
    latency_jitter_ticks: 8   # 200 us of jitter at 40 kHz (the host's scheduling)
sensors:
  accel_bias_mps2: 0.1        # MEMS accelerometer turn-on bias after a static calibration
  gyro_bias_radps: 0.005      # MEMS gyro turn-on bias (0.3 deg/s)
  force_bias_N: 1.0           # residual F/T offset after the start-up calibration (the hand's weight, cables)
  moment_bias_Nm: 0.1
