<?xml version="1.0"?>
<!--
  tiny_arm: a small valid reference model for the URDF loader tests.
  Root link "base" (floating base, no joint above it), a chain of 3 revolute joints (z, y, y) and a fixed
  tool link with mass (exercises fixed-joint merging). Inertias are solid cylinders / boxes about the
  centre of mass. Side file: tiny_arm.yaml.
-->
<robot name="tiny_arm">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.003616666667" ixy="0" ixz="0" iyy="0.003616666667" iyz="0" izz="0.0064"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.002 0 0.05" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001233333333" ixy="0" ixz="0" iyy="0.001233333333" iyz="0" izz="0.0008"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.01 0 0.15" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00618" ixy="0" ixz="0" iyy="0.00618" iyz="0" izz="0.00036"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.003 0.12" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.002478125" ixy="0" ixz="0" iyy="0.002478125" iyz="0" izz="0.00015625"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.24"/></geometry>
    </collision>
  </link>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001016666667" ixy="0" ixz="0" iyy="0.0001016666667" iyz="0" izz="0.0000833333333"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.06"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="40" velocity="3"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="40" velocity="3"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0 0 0.24" rpy="0 0 0"/>
  </joint>
</robot>
