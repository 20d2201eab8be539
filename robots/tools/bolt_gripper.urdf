<?xml version="1.0"?>
<!--
  A two-finger bolt gripper for an industrial flange (ISO 9409, z out of the flange), to mount
  on a ROS-Industrial arm's tool0 (robots[].tool in a problem file). The same geometry as the
  gripper of robots/abb_irb1600.urdf, in the flange frame:
  - gripper_base: body 0.10 x 0.06 m across, 0.08 m along the approach (z);
  - finger_a / finger_b: plates 0.015 x 0.04 m, 0.08 to 0.17 m beyond the flange, on prismatic
    joints along x; finger_b mimics finger_a (multiplier -1). A planner keeps the fingers at
    joint value 0: open, a 0.06 m slot along x, open along y, for bolts, resin cartridges and
    drill steels up to ~0.05 m thick.
  - tcp: the grasp frame, 0.15 m beyond the flange between the fingers; +z = approach,
    fingers close along +-x. A bolt held across the fingers lies along tcp y.
-->
<robot name="bolt_gripper">
  <material name="grey"><color rgba="0.3 0.3 0.32 1"/></material>
  <link name="gripper_base">
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.08"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.08"/></geometry>
    </collision>
  </link>
  <joint name="finger_a_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="finger_a"/>
    <origin xyz="-0.0375 0 0.125" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.025" effort="100" velocity="0.1"/>
  </joint>
  <link name="finger_a">
    <visual>
      <geometry><box size="0.015 0.04 0.09"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <geometry><box size="0.015 0.04 0.09"/></geometry>
    </collision>
  </link>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="finger_b"/>
    <origin xyz="0.0375 0 0.125" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.025" upper="0" effort="100" velocity="0.1"/>
    <mimic joint="finger_a_joint" multiplier="-1" offset="0"/>
  </joint>
  <link name="finger_b">
    <visual>
      <geometry><box size="0.015 0.04 0.09"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <geometry><box size="0.015 0.04 0.09"/></geometry>
    </collision>
  </link>
  <joint name="tcp_joint" type="fixed">
    <parent link="gripper_base"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="tcp"/>
</robot>
