<?xml version="1.0"?>
<!-- A one-joint arm whose visuals are mesh files (package:// and relative); collisions are boxes.
     package://data is this folder when the problem's package_path names its parent. -->
<robot name="mesh_arm">
  <material name="teal"><color rgba="0 0.6 0.5 1"/></material>
  <link name="base_link">
    <visual><geometry><mesh filename="package://data/meshes/pillar.stl"/></geometry><material name="teal"/></visual>
    <collision><origin xyz="0 0 0.15"/><geometry><box size="0.1 0.1 0.3"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="arm"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="1"/>
  </joint>
  <link name="arm">
    <visual><origin xyz="0.2 0 0" rpy="0 1.5708 0"/><geometry><mesh filename="meshes/pillar.stl" scale="0.5 0.5 1"/></geometry></visual>
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.3 0.05 0.05"/></geometry></collision>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="arm"/><child link="tool0"/><origin xyz="0.4 0 0" rpy="3.14159265 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
