<?xml version="1.0"?>
<!-- A one-joint arm whose root is not its base link: base_link sits 0.5 m above the root
     "world", so a problem's base_pose must place base_link, not the root. -->
<robot name="tool_arm">
  <link name="world"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/><child link="base_link"/><origin xyz="0 0 0.5"/>
  </joint>
  <link name="base_link">
    <visual><geometry><mesh filename="meshes/pillar.stl" scale="1 1 0.5"/></geometry></visual>
    <collision><origin xyz="0 0 0.075"/><geometry><box size="0.1 0.1 0.15"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="arm"/>
    <origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="1"/>
  </joint>
  <link name="arm">
    <visual><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.04 0.04"/></geometry></visual>
    <collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.04 0.04"/></geometry></collision>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="arm"/><child link="tool0"/><origin xyz="0.3 0 0" rpy="3.14159265 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
