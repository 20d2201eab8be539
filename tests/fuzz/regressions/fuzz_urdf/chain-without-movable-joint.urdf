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
  <!-- world-fixed origin of the planar joint (floor level); no type="fixed">
    <parent link="platform"/>
    <child link="tool0"/>
    <origin xyz="0.19 0 0.1" rpy="3.141592653589793 0 0"/>
  </joint>
  <!-- top-face centre of the held object; +z points down (top grasp) -->
  <link name="tool0"/>
</robot>
