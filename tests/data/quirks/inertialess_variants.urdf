<?xml version="1.0"?>
<!-- the inertialess rule's other cases: a continuous joint (spin_joint, rotated origin, axis 1 1 0) whose point-mass child carries another pin (twist_joint) with its point mass on both axes: both held (inertialess_moving_leaf twice); a prismatic joint (slide_joint) moving a point mass along its axis: it moves (a slider's mass is its inertia) -->
<robot name="quirk">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="10" velocity="2"/>
  </joint>
  <link name="spin_link">
    <inertial>
      <origin xyz="0.02 0.02 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="spin_joint" type="continuous">
    <parent link="link1"/>
    <child link="spin_link"/>
    <origin xyz="0.03 0 0.1" rpy="0.3 0.2 0"/>
    <axis xyz="1 1 0"/>
    <limit effort="1" velocity="2"/>
  </joint>
  <link name="twist_link">
    <inertial>
      <origin xyz="0.01 0.01 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="twist_joint" type="revolute">
    <parent link="spin_link"/>
    <child link="twist_link"/>
    <origin xyz="0.01 0.01 0" rpy="0 0 0"/>
    <axis xyz="2 2 0"/>
    <limit lower="-1.0" upper="1.0" effort="1" velocity="2"/>
  </joint>
  <link name="slide_link">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="slide_joint" type="prismatic">
    <parent link="link1"/>
    <child link="slide_link"/>
    <origin xyz="-0.03 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="10" velocity="0.5"/>
  </joint>
</robot>
