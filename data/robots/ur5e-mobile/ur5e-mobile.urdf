<?xml version="1.0"?>
<!-- A UR5e-class arm on an omnidirectional (mecanum-wheel) platform, for tenon (docs/robots.md).

     The arm and its gripper palm are data/robots/ur5e/ur5e.urdf, unchanged: UR5e Denavit-Hartenberg
     parameters from Universal Robots, "DH Parameters for calculations of kinematics and dynamics"
     (support article on universal-robots.com, UR e-Series table):
       d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 (m).

     The platform: one box 0.96 x 0.79 x 0.30 m standing on the floor, the arm's base on its top
     surface 0.30 m ahead of its centre, on its long axis (base_footprint's x). The size is that of
     the common omnidirectional platforms that carry an arm of this class: the footprint is the
     chassis of Clearpath Robotics' Ridgeback as its published description gives it (ridgeback_description:
     chassis_length 0.960 m, chassis_width 0.793 m, deck_height 0.280 m); the box's 0.30 m height
     (the deck rounded up) and the arm's place on it are our own choices. The wheels are inside the box; nothing sticks out.

     Use it with base: mobile, base_link: base_footprint and tool_link: tool0: base_footprint is the
     floor under the platform's centre, x forward, z up. -->
<robot name="ur5e-mobile">
  <link name="base_footprint"/>
  <joint name="platform_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="platform"/>
  </joint>
  <link name="platform">
    <collision name="platform">
      <origin xyz="0 0 0.15"/>
      <geometry><box size="0.96 0.79 0.30"/></geometry>
    </collision>
  </link>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="platform"/>
    <child link="base_link"/>
    <origin xyz="0.30 0 0.30" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <collision name="base">
      <origin xyz="0 0 0.045"/>
      <geometry><cylinder radius="0.076" length="0.09"/></geometry>
    </collision>
  </link>

  <link name="shoulder_link">
    <collision name="shoulder">
      <origin xyz="0 0 0.125"/>
      <geometry><cylinder radius="0.06" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="150" velocity="3.14"/>
  </joint>

  <link name="upper_arm_link">
    <collision name="upper_arm">
      <origin xyz="-0.2125 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.054" length="0.30"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="150" velocity="3.14"/>
  </joint>

  <link name="forearm_link">
    <collision name="forearm">
      <origin xyz="-0.1961 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.045" length="0.28"/></geometry>
    </collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141593" upper="3.141593" effort="150" velocity="3.14"/>
  </joint>

  <link name="wrist_1_link">
    <collision name="wrist_1">
      <origin xyz="0 0 0.09"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="28" velocity="3.14"/>
  </joint>

  <link name="wrist_2_link">
    <collision name="wrist_2">
      <origin xyz="0 0 0.06"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="28" velocity="3.14"/>
  </joint>

  <link name="wrist_3_link">
    <collision name="wrist_3">
      <origin xyz="0 0 0.08"/>
      <geometry><cylinder radius="0.038" length="0.035"/></geometry>
    </collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="28" velocity="3.14"/>
  </joint>

  <!-- The flange: DH frame 6. -->
  <link name="tool0"/>
  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>

  <!-- The gripper body: 0.05 x 0.125 x 0.07 m in front of the flange; the finger pads' centre,
       the grasp frame, is 0.095 m in front of the flange. -->
  <link name="gripper_palm">
    <collision name="gripper_palm">
      <origin xyz="0 0 0.035"/>
      <geometry><box size="0.05 0.125 0.07"/></geometry>
    </collision>
  </link>
  <joint name="gripper_mount_joint" type="fixed">
    <parent link="tool0"/>
    <child link="gripper_palm"/>
  </joint>
</robot>
