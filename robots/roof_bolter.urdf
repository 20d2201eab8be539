<?xml version="1.0"?>
<!--
  Roof bolter boom (own model: no public kinematics of the Kentucky testbed exist; sizes
  from robots/README.md, Sources "Roof bolter and the mine setting").

  Frames: base_link is the floor point under the centre of the machine frame, x forward
  (toward the face), z up. The machine frame is a fixed 1.0 x 0.8 x 0.5 m box on the floor.

  Chain (all four joints on base_link -> tool0):
    mast_swing   revolute about vertical z, -90..+90 deg; the mast axis stands 0.62 m in front
                 of base_link (0.12 m ahead of the frame's front face), mast r 0.075 m, 0.05 to
                 1.65 m above the floor.
    boom_lift    prismatic along z, 0..1.2 m; the boom (1.2 x 0.14 x 0.12 m rail, pointing away
                 from the mast along the swing direction) has its centre line 0.2 m above
                 the floor at q = 0.
    drill_reach  prismatic along the boom, 0..0.8 m; the drill-head slide rides on top of
                 the boom, 0.30 m from the mast axis at q = 0.
    wrist_rotate revolute about the vertical, -180..+180 deg; the drill head (cylinder
                 r 0.07, 0.25 m tall) with the bolt chuck on top.
  Closed form (what tests/kinematics/fk_reference.py checks):
    tool0 = ( 0.62 + (0.30 + reach) cos(swing), (0.30 + reach) sin(swing), 0.585 + lift ),
    rotation Rz(swing + wrist).  tool0 height range 0.585..1.785 m; horizontal distance
    from base_link 0.92..1.72 m straight ahead (0.30..1.10 m from the mast axis).

  tool0 is on the wrist axis, 0.01 m above the top of the drill head, and its +z points
  straight UP in every configuration (the approach direction of the drill head is up).
  It is the bottom end of the held bolt: a bolt grasp is tool0 in the bolt frame with
  IDENTITY rotation, offset along the bolt axis only. With the bolt frame at the bolt's
  centre and z along the bolt (tip up), a bolt of length L is grasped with
    tool_in_object = xyz (0, 0, -L/2), rpy (0, 0, 0)
  (symmetric about z; the wrist turns the bolt about its own axis).

  Roof-bolting step (the paper's Sec. 6, bolt placement): the ABB arm brings the bolt,
  VERTICAL, to the handover point and holds it from the side, at a height where the
  bolt's bottom end is within 0.585..1.785 m. The bolter swings, lifts and reaches so that
  tool0 comes up under the bolt's bottom end (tool0 z = bolt axis), takes it, and carries
  it upright to the drilled hole: the place pose is the bolt vertical under the hole with
  its tip 5-10 mm below the roof plane (roof at 2.4 m; the roof is a fixed obstacle, so the
  planned place pose must not touch it). Reach: with the frame on the floor the bolter puts
  a 1.2 m bolt tip 0.01 m under the roof at 1.5 m from base_link with lift 0.605 and reach 0.58;
  bolts from 0.61 m to 1.80 m long fit vertically under a 2.4 m roof. Pushing the bolt into
  the hole is the remaining straight +z stroke of boom_lift (up to 1.2 - lift), executed by
  the machine and not part of the geometric plan (the hole is not in the collision world).

  Speeds and efforts are plausible hydraulic values (0.4 rad/s swing, 0.15 m/s lift,
  0.2 m/s reach, 1 rad/s wrist), not measured.
-->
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
