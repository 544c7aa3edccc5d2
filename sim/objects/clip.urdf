<?xml version="1.0"?>
<!-- Tensor-bandage clip: 35 x 20 x 6 mm, 3 g. Link origin = geometric centre (bounding-box centre) = centre of mass. -->
<robot name="clip">
  <material name="beige"><color rgba="0.85 0.78 0.62 1"/></material>
  <link name="clip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="1.09e-07" ixy="0" ixz="0" iyy="3.153e-07" iyz="0" izz="4.063e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.035 0.02 0.006"/></geometry>
      <material name="beige"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.035 0.02 0.006"/></geometry>
    </collision>
  </link>
</robot>
