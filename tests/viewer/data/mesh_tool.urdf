<?xml version="1.0"?>
<!-- A tool whose visual is a mesh file relative to this URDF. -->
<robot name="mesh_tool">
  <link name="hand">
    <visual><geometry><mesh filename="meshes/rock.obj" scale="0.3 0.3 0.3"/></geometry></visual>
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.06 0.05 0.06"/></geometry></collision>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="hand"/><child link="tip"/><origin xyz="0 0 0.06"/>
  </joint>
  <link name="tip"/>
</robot>
