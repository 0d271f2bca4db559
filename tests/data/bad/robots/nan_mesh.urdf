<?xml version="1.0"?>
<!-- a one-joint arm whose link mesh has a NaN vertex (tests/data/bad/urdf_nan_vertex.yaml) -->
<robot name="nan_mesh">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <geometry><mesh filename="meshes/nan_vertex.stl"/></geometry>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
</robot>
