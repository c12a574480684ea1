<?xml version="1.0"?>
<!-- A URDF whose link mesh is the device /dev/zero (urdf_mesh_is_dev_zero.yaml). -->
<robot name="mesh_dev_zero">
  <link name="base_link"/>
  <link name="tool">
    <collision>
      <geometry><mesh filename="/dev/zero"/></geometry>
    </collision>
  </link>
  <joint name="swing" type="revolute">
    <parent link="base_link"/>
    <child link="tool"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
</robot>
