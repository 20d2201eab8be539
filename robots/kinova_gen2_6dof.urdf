<?xml version="1.0"?>
<!--
  Kinova Gen2 (JACO2) 6-DOF, j2n6s300, for the gtamp packaging domain.

  Kinematics: exactly the DH table of robots/README.md, Sources (Kinova's own constants,
  kinova-ros kinova_driver): T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i),
    i  a      alpha  d         theta
    1  0      pi/2   0.2755    -q1
    2  0.410  pi     0         q2 - pi/2
    3  0      pi/2   -0.0098   q3 + pi/2
    4  0      pi/3   -0.25008  q4
    5  0      pi/3   -0.08556  q5 - pi
    6  0      pi     -0.20278  q6 + pi/2
  Conversion to URDF: the frame of link_i is DH frame i-1 turned by theta_i, so
    origin(joint_1) = Rz(0) with axis -z (theta_1 = -q1),
    origin(joint_i) = Tz(d_{i-1}) Tx(a_{i-1}) Rx(alpha_{i-1}) Rz(theta_i offset), axis +z,
    origin(tool0)   = Tz(d_6) Rx(alpha_6)   =>  tool0 IS DH frame 6 (tool offset = identity).
  tests/kinematics/fk_reference.py checks this file against the DH table (error < 1e-12).

  Joint angles use the kinova-ros / firmware convention (rad): joint_2 in [47, 313] deg,
  joint_3 in [19, 341] deg, joints 1, 4, 5, 6 continuous. q2 = q3 = 180 deg puts upper arm
  and forearm straight up; q5 = 0 is the straight wrist, q5 = 180 deg the fully bent one
  (120 deg). At q1 = 0 the arm moves in the base x-z plane and q2 < 180 deg leans it
  toward +x. The all-zero configuration is NOT valid (outside the joint_2 / joint_3 limits,
  upper arm pointing down into the base).
  Recommended home: q = (0, 180, 240, 90, 180, 0) deg = (0, pi, 4pi/3, pi/2, pi, 0) rad:
  upper arm vertical, hand pointing straight down 0.29 m in front of the base axis,
  tool0 at (0.2907, -0.0098, 0.565) in base_link, fingers closing along base x.

  Speeds 36 deg/s (joints 1-3) and 48 deg/s (joints 4-6) from robots.md; efforts are peak
  torques in N m (20 for the wrist as in kinova-ros; 40 / 80 / 40 for the big actuators,
  estimates).

  Collision model (cylinders r 0.041 for the big actuators and arm tubes, r 0.0315 for the
  wrist). Wrist points used below, all derived from D3 = 0.2073, D4 = D5 = 0.0741 and the
  60 degree bends: P_a = end of the forearm on the joint-4 axis (0.2073 from the elbow),
  P_b = actuator 5 (midway between DH origins 4 and 5 on the joint-5 axis), P_c = actuator 6
  (0.04278 from DH origin 5 along the joint-6 axis; the "last wrist frame"). tool0 lies
  0.16 m beyond P_c along the approach. The hand is a palm box (0.112 x 0.093 m, from 0.01
  behind P_c to 0.11 beyond it) and two finger plates (0.11 to 0.18 beyond P_c, fingers
  modelled open and fixed) that leave a 0.092 m slot along tool0 x, so a held object up to
  0.08 m wide centred on tool0 touches nothing. base_link is the 0.157 m tall base.

  tool0: grasp centre between the fingers; +z points out of the hand (approach), the
  fingers close along +-x. Grasps are poses of tool0 in the object frame.
-->
<robot name="kinova_gen2_6dof">
  <material name="grey"><color rgba="0.3 0.3 0.32 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <!-- base: 0.157 m tall actuator housing; root, placed in the world by the problem file -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.0785" rpy="0 0 0"/>
      <geometry><cylinder radius="0.041" length="0.157"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0785" rpy="0 0 0"/>
      <geometry><cylinder radius="0.041" length="0.157"/></geometry>
    </collision>
  </link>
  <!-- DH row 1 has theta = -q1: the axis is -z -->
  <joint name="joint_1" type="continuous">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit effort="40" velocity="0.6283185307179586"/>
  </joint>
  <!-- shoulder actuator (joint 1 rotor up to joint 2) -->
  <link name="link_1">
    <visual>
      <origin xyz="0 0 0.23675" rpy="0 0 0"/>
      <geometry><cylinder radius="0.041" length="0.1595"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.23675" rpy="0 0 0"/>
      <geometry><cylinder radius="0.041" length="0.1595"/></geometry>
    </collision>
  </link>
  <!-- DH row 1 fixed part Tz(0.2755) Rx(pi/2), then theta offset Rz(-pi/2) of row 2 -->
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.2755" rpy="0 1.5707963267948966 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.8203047484373349" upper="5.462880558742251" effort="80" velocity="0.6283185307179586"/>
  </joint>
  <!-- upper arm, joint 2 to joint 3 (a2 = 0.410 along x) -->
  <link name="link_2">
    <visual>
      <origin xyz="0.205 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.041" length="0.45"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.205 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.041" length="0.45"/></geometry>
    </collision>
  </link>
  <!-- row 2: Tx(0.410) Rx(pi); row 3 offset Rz(+pi/2) -->
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.41 0 0" rpy="3.141592653589793 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.3316125578789226" upper="5.951572749300663" effort="40" velocity="0.6283185307179586"/>
  </joint>
  <!-- elbow actuator + forearm tube to the end of the forearm P_a (D3 = 0.2073 along the joint-4 axis) -->
  <link name="link_3">
    <visual>
      <origin xyz="0 0.08865 -0.0098" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
      <geometry><cylinder radius="0.041" length="0.2373"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.08865 -0.0098" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
      <geometry><cylinder radius="0.041" length="0.2373"/></geometry>
    </collision>
  </link>
  <!-- row 3: Tz(-0.0098) Rx(pi/2); row 4 offset 0 -->
  <joint name="joint_4" type="continuous">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 -0.0098" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377580409572781"/>
  </joint>
  <!-- first 60-degree wrist segment, P_a (extended 0.02 m back into the forearm) to actuator 5 (P_b) -->
  <link name="link_4">
    <visual>
      <origin xyz="0 0.013524 -0.230725" rpy="3.141592653589793 -0.5235987755982988 1.5707963267948966"/>
      <geometry><cylinder radius="0.0315" length="0.094097"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.013524 -0.230725" rpy="3.141592653589793 -0.5235987755982988 1.5707963267948966"/>
      <geometry><cylinder radius="0.0315" length="0.094097"/></geometry>
    </collision>
  </link>
  <!-- row 4: Tz(-0.25008) Rx(pi/3); row 5 offset Rz(-pi) -->
  <joint name="joint_5" type="continuous">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 -0.25008" rpy="-1.0471975511965976 0 -3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377580409572781"/>
  </joint>
  <!-- second 60-degree wrist segment, actuator 5 (P_b) to actuator 6 (P_c), extended 0.02 m beyond P_c -->
  <link name="link_5">
    <visual>
      <origin xyz="0 0.023524 -0.083525" rpy="3.141592653589793 -0.5235987755982988 1.5707963267948966"/>
      <geometry><cylinder radius="0.0315" length="0.094097"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.023524 -0.083525" rpy="3.141592653589793 -0.5235987755982988 1.5707963267948966"/>
      <geometry><cylinder radius="0.0315" length="0.094097"/></geometry>
    </collision>
  </link>
  <!-- row 5: Tz(-0.08556) Rx(pi/3); row 6 offset Rz(+pi/2) -->
  <joint name="joint_6" type="continuous">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 -0.08556" rpy="0 -1.0471975511965976 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377580409572781"/>
  </joint>
  <!-- actuator 6 and palm: 0.01 m behind P_c to 0.11 m beyond it (approach = -z of this frame) -->
  <link name="link_6">
    <visual>
      <origin xyz="0 0 -0.09278" rpy="0 0 0"/>
      <geometry><box size="0.112 0.093 0.12"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.09278" rpy="0 0 0"/>
      <geometry><box size="0.112 0.093 0.12"/></geometry>
    </collision>
  </link>
  <joint name="link_6_to_finger_a" type="fixed">
    <parent link="link_6"/>
    <child link="finger_a"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- finger plate (fingers open), 0.11 to 0.18 m beyond P_c; the slot between the plates is 0.092 m wide along tool0 x -->
  <link name="finger_a">
    <visual>
      <origin xyz="0.051 0 -0.18778" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.051 0 -0.18778" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.07"/></geometry>
    </collision>
  </link>
  <joint name="link_6_to_finger_b" type="fixed">
    <parent link="link_6"/>
    <child link="finger_b"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- finger plate (fingers open), 0.11 to 0.18 m beyond P_c; the slot between the plates is 0.092 m wide along tool0 x -->
  <link name="finger_b">
    <visual>
      <origin xyz="-0.051 0 -0.18778" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="-0.051 0 -0.18778" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.07"/></geometry>
    </collision>
  </link>
  <!-- DH row 6 fixed part Tz(-0.20278) Rx(pi): tool0 IS DH frame 6 (tool offset = identity), 0.16 m beyond P_c, z = approach -->
  <joint name="link_6_to_tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 -0.20278" rpy="3.141592653589793 0 0"/>
  </joint>
  <!-- grasp centre between the fingers; +z out of the hand; fingers close along +-x -->
  <link name="tool0"/>
</robot>
