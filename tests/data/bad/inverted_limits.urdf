<?xml version="1.0"?>
<!-- A URDF whose joint limits are inverted (urdf_inverted_joint_limits.yaml). -->
<robot name="inverted">
  <link name="base_link"/>
  <link name="tool"/>
  <joint name="swing" type="revolute">
    <parent link="base_link"/>
    <child link="tool"/>
    <axis xyz="0 0 1"/>
    <limit lower="1.5" upper="-1.5" effort="1" velocity="1"/>
  </joint>
</robot>
