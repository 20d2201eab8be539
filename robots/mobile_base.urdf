<?xml version="1.0"?>
<!--
  Box-moving mobile manipulator (PR2-sized base, own lift/platform; sizes from
  robots/README.md, Sources "PR2 base").

  Frames: base_link is a world-fixed origin with no geometry, on the floor. The planar
  joint base_planar (axis z) moves the body frame: x, y (m) in the base_link plane, then
  yaw (rad) about z; the loader expands it to base_planar/x, base_planar/y, base_planar/yaw.
  The body frame is on the floor under the centre of the base, x forward.

  Chain: base_planar (planar) -> body -> lift (prismatic z, 0..0.33 m, the PR2 torso range
  and speed 0.013 m/s) -> carriage -> platform (fixed) -> tool0 (fixed).
    body      collision box 0.65 x 0.65 x 0.35 m (PR2 base collision box), bottom 0.051 m
              above the floor (PR2 base frame height).
    carriage  0.04 m thick plate moving up the front face of the body (x = 0.325..0.365).
    platform  0.30 x 0.30 x 0.02 m carrying platform cantilevered forward from the carriage
              (body x = 0.365..0.665), underside 0.11 m above the floor at lift 0.
    tool0     0.01 m below the centre of the platform's underside: body (0.515, 0, 0.10 + lift),
              rpy (pi, 0, 0): +z points DOWN, +x forward, +y to the robot's right.
  The platform holds ONE object hanging under it (clamp / suction from above): the grasp is
  a top grasp with tool0 at the centre of the object's top face and tool0 z = -object z:
    tool_in_object = xyz (0, 0, h/2), rpy (pi, 0, 0)   for a box of height h
  (add the object's yaw symmetry as needed). Objects of height 0.10..0.43 m standing on the
  floor are reachable; a 0.2 m box on the floor is taken at lift = 0.10 by driving the
  platform over it (0.01 m above its top) and carried at lift 0.33 (bottom 0.23 m above the
  floor). The held 0.2 m box keeps 0.05 m from the carriage and 0.09 m from the body.

  Closed form (what tests/kinematics/fk_reference.py checks):
    tool0 = ( x + 0.515 cos(yaw), y + 0.515 sin(yaw), 0.10 + lift ), rotation Rz(yaw) Rx(pi).
  Recommended home: lift = 0.33 (platform raised), base pose = the problem's start pose.
-->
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
