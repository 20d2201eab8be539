<?xml version="1.0"?>
<!-- mobile placeholder -->
<robot name="mobile_base">
  <material name="grey"><color rgba="0.3 0.3 0.32 1"/></material>
  <material name="blue"><color rgba="0.2 0.3 0.7 1"/></material>
  <!-- world-fixed origin of the planar joint (floor level); no geometry -->
  <link name="base_link"/>
  <!-- x, y (m) in the base_link plane, then yaw (rad) about z; the loader expands it to base_planar/x, /y, /yaw -->
  <joint name="base_planar" type="planar">
    <parent link="base_link"/>
    <child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="200" velocity="1"/>
  </joint>
  <!-- PR2-like base: collision box 0.65 x 0.65 x 0.35 m, bottom 0.051 m above the floor; body frame on the floor, x forward -->
  <link name="body">
    <visual>
      <origin xyz="0 0 0.226" rpy="0 0 0"/>
      <geometry><box size="0.65 0.65 0.35"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.226" rpy="0 0 0"/>
      <geometry><box size="0.65 0.65 0.35"/></geometry>
    </collision>
  </link>
  <!-- lift at the front face of the body (PR2 torso range 0 to 0.33 m, PR2 torso speed) -->
  <joint name="lift" type="prismatic">
    <parent link="body"/>
    <child link="carriage"/>
    <origin xyz="0.325 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.33" effort="10000" velocity="0.013"/>
  </joint>
  <!-- lift carriage, 0.04 m thick, in front of the body's front face -->
  <link name="carriage">
    <visual>
      <origin xyz="0.02 0 0.23" rpy="0 0 0"/>
      <geometry><box size="0.04 0.3 0.34"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0.23" rpy="0 0 0"/>
      <geometry><box size="0.04 0.3 0.34"/></geometry>
    </collision>
  </link>
  <joint name="carriage_to_platform" type="fixed">
    <parent link="carriage"/>
    <child link="platform"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- carrying platform 0.30 x 0.30 x 0.02 m cantilevered forward; the object hangs under it (clamp/suction from above) -->
  <link name="platform">
    <visual>
      <origin xyz="0.19 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.02"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0.19 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.02"/></geometry>
    </collision>
  </link>
  <!-- 0.01 m below the platform's underside, at its centre; rpy (pi,0,0): +z down, +x forward -->
  <joint name="platform_to_tool0" type="fixed">
    <parent link="platform"/>
    <child link="tool0"/>
    <origin xyz="0.19 0 0.1" rpy="3.141592653589793 0 0"/>
  </joint>
  <!-- top-face centre of the held object; +z points down (top grasp) -->
  <link name="tool0"/>
</robot>
