<?xml version="1.0"?>
<!-- Spoon: bowl 45 x 32 x 8 mm on the table + handle 105 x 12 x 3 mm rising from the table at its end to 4 mm under the neck (150 mm long), 30 g. Link origin = geometric centre (bounding-box centre) = centre of mass. -->
<robot name="spoon">
  <material name="steel"><color rgba="0.75 0.75 0.78 1"/></material>
  <link name="spoon">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="2.72e-06" ixy="0" ixz="0" iyy="5.641e-05" iyz="0" izz="5.881e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.0225 0 -0.0005" rpy="0 -0.0380768 0"/>
      <geometry><box size="0.105 0.012 0.003"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="-0.0225 0 -0.0005" rpy="0 -0.0380768 0"/>
      <geometry><box size="0.105 0.012 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0525 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.032 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.0525 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.032 0.008"/></geometry>
    </collision>
  </link>
</robot>
