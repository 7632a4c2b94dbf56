<?xml version="1.0"?>
<!-- Test model: every supported joint type, oblique axes, rotated origins and inertial frames, and a fixed
     joint in the middle of a chain (its child carries further moving joints). -->
<robot name="mixed_joints">
  <link name="base">
    <inertial><origin xyz="0.01 -0.02 0.03" rpy="0.1 0.2 0.3"/><mass value="3.0"/>
      <inertia ixx="0.05" ixy="0.001" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.03"/></inertial>
  </link>
  <link name="a">
    <inertial><origin xyz="0.1 0 0.05" rpy="0 0.4 0"/><mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.008"/></inertial>
  </link>
  <link name="b">
    <inertial><origin xyz="0 0.05 0" rpy="0.3 0 0.2"/><mass value="0.8"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="0" iyy="0.005" iyz="0" izz="0.003"/></inertial>
  </link>
  <link name="bracket">
    <inertial><origin xyz="0.02 0.01 -0.03"/><mass value="0.3"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0004"/></inertial>
  </link>
  <link name="c">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.6"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="d">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.4"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
  </link>
  <link name="marker"/>
  <link name="e">
    <inertial><origin xyz="0 0 0.04"/><mass value="0.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="j_a" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.5 -0.3 0.2"/><axis xyz="1 2 3"/>
    <limit lower="-2" upper="2" effort="50" velocity="5"/></joint>
  <joint name="j_b" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0.2 0 0" rpy="0 0 0.7"/><axis xyz="0 -1 1"/>
    <limit lower="-0.3" upper="0.3" effort="100" velocity="1"/></joint>
  <joint name="j_bracket" type="fixed"><parent link="b"/><child link="bracket"/>
    <origin xyz="0 0.1 0.05" rpy="0.2 0.1 -0.4"/></joint>
  <joint name="j_c" type="continuous"><parent link="bracket"/><child link="c"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/><axis xyz="0 0 -1"/></joint>
  <joint name="j_d" type="revolute"><parent link="bracket"/><child link="d"/>
    <origin xyz="0 -0.05 0" rpy="1.0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="3"/></joint>
  <joint name="j_marker" type="fixed"><parent link="d"/><child link="marker"/>
    <origin xyz="0.1 0 0"/></joint>
  <joint name="j_e" type="revolute"><parent link="base"/><child link="e"/>
    <origin xyz="-0.1 0 0.1" rpy="0 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-1" upper="1" effort="20" velocity="3"/></joint>
</robot>
