<?xml version="1.0"?>
<!--
  ABB IRB 1600, 1.45 m reach version (IRB 1600-6/1.45, -10/1.45), the roof-bolting arm.

  Kinematics from robots/README.md, Sources (ROS-Industrial abb_irb1600_support and the ABB
  data sheet): joint 2 is 0.4865 m above and 0.150 m in front of joint 1; upper arm
  (joint 2 to joint 3) 0.700 m; joint 3 to the wrist centre 0.600 m along the forearm with no
  vertical elbow offset; wrist centre to the mounting flange 0.065 m. Frames follow the
  ROS-Industrial convention: all link frames are parallel to base_link at the zero
  configuration (upper arm vertical, forearm horizontal along +x); axes 1 z, 2 y, 3 y, 4 x,
  5 y, 6 x. Positive axis 2 tilts the upper arm forward, positive axis 3 and axis 5 turn the
  forearm / flange down (ABB sign convention). The joint_4 origin sits 0.300 m along the
  forearm (as in ROS-Industrial); only its position on the axis differs, not the kinematics.
  tests/kinematics/fk_reference.py checks this file against an independent DH model built
  from the same lengths.

  Joint ranges: the DATA SHEET column of robots.md for the 1.45 m version:
    axis 1 +-180, axis 2 -90/+150, axis 3 -245/+65, axis 4 +-200, axis 5 +-115, axis 6 +-400 deg.
  (The ROS-Industrial URDF limits axis 2 to -90/+120; we use the data sheet's +150.)
  Speeds (rad/s) are the ROS-Industrial irb1600_8_145 values: 180, 180, 200, 400, 400,
  460 deg/s. Efforts (N m) are estimates; the data sheet gives none.

  Recommended home: q = (0, 0, 0, 0, 90 deg, 0): upper arm vertical, forearm horizontal,
  flange pointing straight down; tool0 at (0.75, 0, 0.9715). The all-zero configuration
  (flange pointing along +x, tool0 at (0.965, 0, 1.1865)) is collision-free as well.

  Collision model: base foot 0.484 x 0.648 x 0.16 m (the data sheet footprint, 0.484 along
  x assumed), turret box, upper-arm box, elbow/forearm box, rotating forearm cylinder
  (r 0.065, ends 0.06 m before the wrist centre), wrist housing cylinder (r 0.058 along
  axis 5), gripper body 0.08 m long on the flange (on link_6) and two finger plates
  (0.08 to 0.17 m beyond the flange) leaving a 0.06 m slot along tool0 x, open along
  tool0 y, for bolts, resin cartridges and drill steels up to ~0.05 m thick.

  flange: the ROS-Industrial flange/tool0 frame (+z out of the flange; +x points down at
  the zero configuration). tool0 = flange + 0.15 m along its z: grasp centre between the
  fingers, +z = approach, fingers close along +-x. A bolt held across the fingers lies
  along tool0 y.
-->
<robot name="abb_irb1600_145">
  <material name="orange"><color rgba="0.93 0.45 0.1 1"/></material>
  <material name="grey"><color rgba="0.3 0.3 0.32 1"/></material>
  <!-- foot plate 0.484 x 0.648 m, 0.16 m tall -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.484 0.648 0.16"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.484 0.648 0.16"/></geometry>
    </collision>
  </link>
  <!-- axis 1: +-180 deg -->
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="400" velocity="3.141592653589793"/>
  </joint>
  <!-- turret from the foot to above the joint-2 axis -->
  <link name="link_1">
    <visual>
      <origin xyz="0.035 0 0.36" rpy="0 0 0"/>
      <geometry><box size="0.37 0.32 0.4"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0.035 0 0.36" rpy="0 0 0"/>
      <geometry><box size="0.37 0.32 0.4"/></geometry>
    </collision>
  </link>
  <!-- axis 2: data sheet -90/+150 deg (ROS-Industrial URDF uses -90/+120); positive tilts the upper arm forward -->
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.15 0 0.4865" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="2.6179938779914944" effort="400" velocity="3.141592653589793"/>
  </joint>
  <!-- upper arm, 0.700 m from joint 2 to joint 3 -->
  <link name="link_2">
    <visual>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><box size="0.16 0.18 0.86"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><box size="0.16 0.18 0.86"/></geometry>
    </collision>
  </link>
  <!-- axis 3: data sheet -245/+65 deg; positive turns the forearm down; no vertical elbow offset -->
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.7" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.276056667386107" upper="1.1344640137963142" effort="200" velocity="3.4906"/>
  </joint>
  <!-- elbow housing and the fixed rear part of the forearm (to 0.300 m along x) -->
  <link name="link_3">
    <visual>
      <origin xyz="0.09 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.42 0.18 0.2"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0.09 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.42 0.18 0.2"/></geometry>
    </collision>
  </link>
  <!-- axis 4: +-200 deg, along the forearm (joint origin 0.300 m from joint 3 as in ROS-Industrial) -->
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.490658503988659" upper="3.490658503988659" effort="30" velocity="6.9813"/>
  </joint>
  <!-- rotating front part of the forearm, ends 0.06 m before the wrist centre -->
  <link name="link_4">
    <visual>
      <origin xyz="0.12 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.065" length="0.24"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0.12 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.065" length="0.24"/></geometry>
    </collision>
  </link>
  <!-- axis 5: +-115 deg, through the wrist centre (0.600 m from joint 3); positive turns the flange down -->
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.007128639793479" upper="2.007128639793479" effort="30" velocity="6.9813"/>
  </joint>
  <!-- wrist housing around the joint-5 axis -->
  <link name="link_5">
    <visual>
      <origin xyz="0 0 0" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
      <geometry><cylinder radius="0.058" length="0.13"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
      <geometry><cylinder radius="0.058" length="0.13"/></geometry>
    </collision>
  </link>
  <!-- axis 6: +-400 deg; the link_6 frame is on the mounting flange face (0.065 m beyond the wrist centre) -->
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.065 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.981317007977318" upper="6.981317007977318" effort="15" velocity="8.0285"/>
  </joint>
  <!-- gripper body on the flange: 0.08 m along the approach, 0.06 x 0.10 m across -->
  <link name="link_6">
    <visual>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.06 0.1"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.06 0.1"/></geometry>
    </collision>
  </link>
  <joint name="link_6_to_finger_a" type="fixed">
    <parent link="link_6"/>
    <child link="finger_a"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- finger plate 0.08 to 0.17 m beyond the flange; slot 0.06 m wide along tool0 x, open along tool0 y -->
  <link name="finger_a">
    <visual>
      <origin xyz="0.125 0 0.0375" rpy="0 0 0"/>
      <geometry><box size="0.09 0.04 0.015"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.125 0 0.0375" rpy="0 0 0"/>
      <geometry><box size="0.09 0.04 0.015"/></geometry>
    </collision>
  </link>
  <joint name="link_6_to_finger_b" type="fixed">
    <parent link="link_6"/>
    <child link="finger_b"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- finger plate 0.08 to 0.17 m beyond the flange; slot 0.06 m wide along tool0 x, open along tool0 y -->
  <link name="finger_b">
    <visual>
      <origin xyz="0.125 0 -0.0375" rpy="0 0 0"/>
      <geometry><box size="0.09 0.04 0.015"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.125 0 -0.0375" rpy="0 0 0"/>
      <geometry><box size="0.09 0.04 0.015"/></geometry>
    </collision>
  </link>
  <!-- ROS-Industrial flange/tool0 convention: z out of the flange -->
  <joint name="link_6_to_flange" type="fixed">
    <parent link="link_6"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <!-- flange frame: +z = approach, +x = down at the zero configuration -->
  <link name="flange"/>
  <joint name="flange_to_tool0" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <!-- grasp centre between the fingers, 0.15 m beyond the flange; fingers close along +-x -->
  <link name="tool0"/>
</robot>
