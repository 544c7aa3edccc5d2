<?xml version="1.0"?>
<!-- Tweezers: 110 mm long, 10 mm wide; a flat bottom leg (2 mm) and a top leg rising from 2 to 9 mm, 12 g. Link origin = geometric centre (bounding-box centre) = centre of mass. -->
<robot name="tweezers">
  <material name="steel"><color rgba="0.75 0.75 0.78 1"/></material>
  <link name="tweezers">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="2e-07" ixy="0" ixz="0" iyy="1.22e-05" iyz="0" izz="1.22e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><box size="0.11 0.01 0.002"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><box size="0.11 0.01 0.002"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.005 0 0.0005" rpy="0 -0.069886 0"/>
      <geometry><box size="0.1 0.01 0.002"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.005 0 0.0005" rpy="0 -0.069886 0"/>
      <geometry><box size="0.1 0.01 0.002"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.049 0 -0.002" rpy="0 0 0"/>
      <geometry><box size="0.012 0.01 0.004"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="-0.049 0 -0.002" rpy="0 0 0"/>
      <geometry><box size="0.012 0.01 0.004"/></geometry>
    </collision>
  </link>
</robot>
