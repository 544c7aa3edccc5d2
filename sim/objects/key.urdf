<?xml version="1.0"?>
<!-- Key: plastic bow 25 x 25 x 5 mm + blade 35 x 8 x 3 mm (60 mm long), 8 g. Link origin = geometric centre (bounding-box centre) = centre of mass. -->
<robot name="key">
  <material name="brass"><color rgba="0.8 0.65 0.25 1"/></material>
  <link name="key">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="4.333e-07" ixy="0" ixz="0" iyy="2.417e-06" iyz="0" izz="2.817e-06"/>
    </inertial>
    <visual>
      <origin xyz="-0.0175 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.025 0.005"/></geometry>
      <material name="brass"/>
    </visual>
    <collision>
      <origin xyz="-0.0175 0 0" rpy="0 0 0"/>
      <geometry><box size="0.025 0.025 0.005"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0125 0 -0.001" rpy="0 0 0"/>
      <geometry><box size="0.035 0.008 0.003"/></geometry>
      <material name="brass"/>
    </visual>
    <collision>
      <origin xyz="0.0125 0 -0.001" rpy="0 0 0"/>
      <geometry><box size="0.035 0.008 0.003"/></geometry>
    </collision>
  </link>
</robot>
