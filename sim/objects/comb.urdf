<?xml version="1.0"?>
<!-- Comb: 150 x 30 x 4 mm, 15 g. Link origin = geometric centre (bounding-box centre) = centre of mass. -->
<robot name="comb">
  <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
  <link name="comb">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="1.145e-06" ixy="0" ixz="0" iyy="2.814e-05" iyz="0" izz="2.925e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.03 0.004"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.03 0.004"/></geometry>
    </collision>
  </link>
</robot>
