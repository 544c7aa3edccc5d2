<?xml version="1.0"?>
<!-- CRS A255, 5 revolute joints + servo parallel gripper. Generated; dimensions in sim/README.md. -->
<robot name="crs_a255">
  <material name="grey"><color rgba="0.6 0.6 0.62 1"/></material>
  <material name="dark"><color rgba="0.2 0.2 0.22 1"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material>
  <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="0.1072" ixy="0" ixz="0" iyy="0.1072" iyz="0" izz="0.081"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.2"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="turret">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.004404" ixy="0" ixz="0" iyy="0.004404" iyz="0" izz="0.00735"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.054"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.054"/></geometry>
    </collision>
  </link>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0 0 0.127" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01135" ixy="0" ixz="0" iyy="0.01117" iyz="0" izz="0.001017"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.127" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.254"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.127" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.254"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 0.127" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.006702" ixy="0" ixz="0" iyy="0.006612" iyz="0" izz="0.00041"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.127" rpy="0 0 0"/>
      <geometry><box size="0.04 0.05 0.254"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.127" rpy="0 0 0"/>
      <geometry><box size="0.04 0.05 0.254"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <link name="wrist">
    <inertial>
      <origin xyz="0 0 0.0255" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0001542" ixy="0" ixz="0" iyy="0.0001275" iyz="0" izz="0.0001083"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0285" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.045"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0285" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.045"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.022" length="0.055"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="hand">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0001875" ixy="0" ixz="0" iyy="3.75e-05" iyz="0" izz="0.0001875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.09 0.03"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.03 0.09 0.03"/></geometry>
    </collision>
  </link>
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0.003 0.03" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="9.09e-06" ixy="0" ixz="0" iyy="9.81e-06" iyz="0" izz="9e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0.003 0.03" rpy="0 0 0"/>
      <geometry><box size="0.018 0.006 0.06"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0.003 0.03" rpy="0 0 0"/>
      <geometry><box size="0.018 0.006 0.06"/></geometry>
    </collision>
  </link>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 -0.003 0.03" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="9.09e-06" ixy="0" ixz="0" iyy="9.81e-06" iyz="0" izz="9e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.003 0.03" rpy="0 0 0"/>
      <geometry><box size="0.018 0.006 0.06"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 -0.003 0.03" rpy="0 0 0"/>
      <geometry><box size="0.018 0.006 0.06"/></geometry>
    </collision>
  </link>
  <link name="tcp">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-07" ixy="0" ixz="0" iyy="1e-07" iyz="0" izz="1e-07"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="turret"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7053" upper="2.7053" effort="200" velocity="3.6652"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="turret"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.2217" effort="200" velocity="3.6652"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 0.254" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.34907" upper="3.4034" effort="120" velocity="3.6652"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="forearm"/>
    <child link="wrist"/>
    <origin xyz="0 0 0.254" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.4034" upper="3.4034" effort="40" velocity="11.781"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="wrist"/>
    <child link="hand"/>
    <origin xyz="0 0 0.051" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.7925" upper="2.7925" effort="10" velocity="23.562"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand"/>
    <child link="finger_left"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="20" velocity="0.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand"/>
    <child link="finger_right"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.03" effort="20" velocity="0.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
  </joint>
</robot>
