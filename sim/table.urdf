<?xml version="1.0"?>
<!-- The table: top at z = 0. -->
<robot name="table">
  <material name="wood"><color rgba="0.7 0.55 0.38 1"/></material>
  <link name="top">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="1 1.2 0.04"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="0.25 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="1 1.2 0.04"/></geometry>
    </collision>
  </link>
</robot>
