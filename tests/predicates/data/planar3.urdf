<?xml version="1.0"?>
<!-- A 3-link planar arm (test fixture): revolute z joints, links 0.40, 0.30, 0.15 m along x,
     5 cm thick boxes centred on z = 0; tool0 at the end of link 3, x along the link. -->
<robot name="planar3">
  <link name="base_link"><collision><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="l1"><collision><origin xyz="0.2 0 0"/><geometry><box size="0.36 0.03 0.05"/></geometry></collision></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2.8" upper="2.8" effort="1" velocity="1"/></joint>
  <link name="l2"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.26 0.03 0.05"/></geometry></collision></link>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2.8" upper="2.8" effort="1" velocity="1"/></joint>
  <link name="l3"><collision><origin xyz="0.085 0 0"/><geometry><box size="0.11 0.03 0.05"/></geometry></collision></link>
  <joint name="jt" type="fixed"><parent link="l3"/><child link="tool0"/><origin xyz="0.15 0 0"/></joint>
  <link name="tool0"/>
</robot>
