<?xml version="1.0"?>
<!-- The KUKA youBot as tenon models it (docs/youbot.md): the kinematics of the youbot_description
     URDF and its collision meshes replaced by their bounding boxes. Each collision body of the
     closed-form model (robot::make_youbot) is one link here, named as that body; the four base
     bodies hang from base_link through fixed joints at its origin. Units m and rad. The gripper's
     fingers are not links: tenon takes them from the problem file (a parallel gripper). -->
<robot name="youbot">
  <link name="base_footprint"/>
  <!-- base_link 0.084 m above the floor: casters 0.034 m below base_link, wheel radius 0.05 m. -->
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.084" rpy="0 0 0"/>
  </joint>
  <link name="base_link"/>

  <link name="chassis">
    <collision name="chassis">
      <origin xyz="0 0 -0.0315"/>
      <geometry><box size="0.572 0.360 0.105"/></geometry>
    </collision>
  </link>
  <joint name="chassis_joint" type="fixed">
    <parent link="base_link"/>
    <child link="chassis"/>
  </joint>
  <link name="top_cover">
    <collision name="top_cover">
      <origin xyz="0.0075 0 0.039"/>
      <geometry><box size="0.289 0.242 0.028"/></geometry>
    </collision>
  </link>
  <joint name="top_cover_joint" type="fixed">
    <parent link="base_link"/>
    <child link="top_cover"/>
  </joint>
  <link name="rear_plate">
    <collision name="rear_plate">
      <origin xyz="-0.159 0 0.046"/>
      <geometry><box size="0.2485 0.3224 0.0483"/></geometry>
    </collision>
  </link>
  <joint name="rear_plate_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rear_plate"/>
  </joint>
  <link name="front_laser">
    <collision name="front_laser">
      <origin xyz="0.300 0 -0.030"/>
      <geometry><box size="0.050 0.050 0.070"/></geometry>
    </collision>
  </link>
  <joint name="front_laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="front_laser"/>
  </joint>

  <link name="arm_link_0">
    <collision name="arm_link_0">
      <origin xyz="0.0137 0 0.0065"/>
      <geometry><box size="0.206 0.187 0.078"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_0" type="fixed">
    <parent link="base_link"/>
    <child link="arm_link_0"/>
    <origin xyz="0.143 0 0.046" rpy="0 0 0"/>
  </joint>

  <link name="arm_link_1">
    <collision name="arm_link_1">
      <origin xyz="0 0 0.003"/>
      <geometry><cylinder radius="0.085" length="0.106"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_1" type="revolute">
    <parent link="arm_link_0"/>
    <child link="arm_link_1"/>
    <origin xyz="0.024 0 0.096" rpy="0 0 2.967060"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="5.899213" effort="9.5" velocity="1.5708"/>
  </joint>

  <link name="arm_link_2">
    <collision name="arm_link_2">
      <origin xyz="0.0008 -0.0409 0.0740"/>
      <geometry><box size="0.0745 0.0823 0.2200"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_2" type="revolute">
    <parent link="arm_link_1"/>
    <child link="arm_link_2"/>
    <origin xyz="0.033 0 0.019" rpy="0 -1.134464 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.705260" effort="9.5" velocity="1.5708"/>
  </joint>

  <link name="arm_link_3">
    <collision name="arm_link_3">
      <origin xyz="0 0.0370 0.0678"/>
      <geometry><box size="0.0591 0.0750 0.1920"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_3" type="revolute">
    <parent link="arm_link_2"/>
    <child link="arm_link_3"/>
    <origin xyz="0 0 0.155" rpy="0 2.548181 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-5.183628" upper="0" effort="6" velocity="1.5708"/>
  </joint>

  <link name="arm_link_4">
    <collision name="arm_link_4">
      <origin xyz="0 0 0.0254"/>
      <geometry><box size="0.0581 0.0987 0.1168"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_4" type="revolute">
    <parent link="arm_link_3"/>
    <child link="arm_link_4"/>
    <origin xyz="0 0 0.135" rpy="0 -1.788962 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="3.577925" effort="2" velocity="1.5708"/>
  </joint>

  <link name="arm_link_5">
    <collision name="arm_link_5">
      <origin xyz="0.003 0 -0.0427"/>
      <geometry><box size="0.053 0.096 0.041"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_5" type="revolute">
    <parent link="arm_link_4"/>
    <child link="arm_link_5"/>
    <origin xyz="-0.002 0 0.130" rpy="0 0 2.923426"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="5.846853" effort="1" velocity="1.5708"/>
  </joint>

  <!-- gripper_palm_link of the description; it coincides with arm_link_5. -->
  <link name="palm">
    <collision name="palm">
      <origin xyz="0.0027 0 0.0050"/>
      <geometry><box size="0.0507 0.0932 0.0549"/></geometry>
    </collision>
  </link>
  <joint name="gripper_palm_joint" type="fixed">
    <parent link="arm_link_5"/>
    <child link="palm"/>
  </joint>
</robot>
