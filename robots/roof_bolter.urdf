<?xml version="1.0"?>
<!-- bolter placeholder -->
<robot name="roof_bolter">
  <material name="yellow"><color rgba="0.9 0.75 0.1 1"/></material>
  <material name="grey"><color rgba="0.3 0.3 0.32 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <!-- machine frame 1.0 x 0.8 x 0.5 m standing on the floor; base_link = floor point under its centre, x forward -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="1 0.8 0.5"/></geometry>
      <material name="yellow"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="1 0.8 0.5"/></geometry>
    </collision>
  </link>
  <!-- mast turntable 0.12 m in front of the frame's front face (x = 0.5) -->
  <joint name="mast_swing" type="revolute">
    <parent link="base_link"/>
    <child link="mast"/>
    <origin xyz="0.62 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="3000" velocity="0.4"/>
  </joint>
  <!-- mast column, r 0.075 m, 0.05 to 1.65 m above the floor -->
  <link name="mast">
    <visual>
      <origin xyz="0 0 0.85" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="1.6"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.85" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="1.6"/></geometry>
    </collision>
  </link>
  <!-- boom carriage; boom centre line 0.2 m above the floor at q = 0 -->
  <joint name="boom_lift" type="prismatic">
    <parent link="mast"/>
    <child link="boom"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.2" effort="20000" velocity="0.15"/>
  </joint>
  <!-- boom rail 1.2 x 0.14 x 0.12 m, from the mast axis forward -->
  <link name="boom">
    <visual>
      <origin xyz="0.6 0 0" rpy="0 0 0"/>
      <geometry><box size="1.2 0.14 0.12"/></geometry>
      <material name="yellow"/>
    </visual>
    <collision>
      <origin xyz="0.6 0 0" rpy="0 0 0"/>
      <geometry><box size="1.2 0.14 0.12"/></geometry>
    </collision>
  </link>
  <!-- drill-head slide on top of the boom; 0.3 m from the mast axis at q = 0 -->
  <joint name="drill_reach" type="prismatic">
    <parent link="boom"/>
    <child link="slide"/>
    <origin xyz="0.3 0 0.06" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8" effort="5000" velocity="0.2"/>
  </joint>
  <!-- slide carriage 0.2 x 0.14 x 0.06 m -->
  <link name="slide">
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.2 0.14 0.06"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.2 0.14 0.06"/></geometry>
    </collision>
  </link>
  <!-- wrist rotation about the vertical (the bolt axis) -->
  <joint name="wrist_rotate" type="revolute">
    <parent link="slide"/>
    <child link="drill_head"/>
    <origin xyz="0 0 0.065" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="300" velocity="1"/>
  </joint>
  <!-- drill head with the bolt chuck on top, r 0.07 m, 0.25 m tall -->
  <link name="drill_head">
    <visual>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.25"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="drill_head_to_tool0" type="fixed">
    <parent link="drill_head"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.26" rpy="0 0 0"/>
  </joint>
  <!-- bottom end of the held bolt, 0.01 m above the drill head; +z = up = along the bolt -->
  <link name="tool0"/>
</robot>
