<?xml version="1.0"?>
<!-- A UR5e-class 6-joint arm with a parallel gripper, for tenon (docs/robots.md).

     Kinematics: the UR5e's published Denavit-Hartenberg parameters, from Universal Robots,
     "DH Parameters for calculations of kinematics and dynamics" (support article on
     universal-robots.com, UR e-Series table):
       d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 (m),
       alpha1 = pi/2, alpha4 = pi/2, alpha5 = -pi/2, the other a, d and alpha zero.
     Each link frame here is the DH frame i-1 turned by joint i; joint i+1 sits at
     Trans(a_i, 0, d_i) * Rx(alpha_i) in it, so forward kinematics equals the DH product.
     Joint ranges: +-2 pi, the elbow +-pi, as the manufacturer's ROS description sets them.

     Collision geometry: cylinders along the DH segments, sized to the arm's outer dimensions
     (about 0.15 m base and shoulder, 0.09-0.11 m links, 0.08 m wrist); not the real housings.
     The DH model puts the upper arm and the forearm in one plane, which the real arm offsets by
     about 0.13 m; link collisions of this model are therefore only indicative.

     Gripper: a palm box fixed below tool0 and two fingers on prismatic joints, a parallel
     gripper of the Robotiq 2F-85's class (85 mm stroke). The finger figures are our own, not
     the vendor's: pads 0.02 m across, 0.01 m thick, 0.05 m long, each sliding 0.0425 m along
     the grasp frame's y axis, the grasp frame at (0, 0, 0.095) in tool0. Closed, the pads'
     inner faces touch on the grasp frame's x-z plane. A problem file takes this gripper with
     finger_joints: "left_finger_joint right_finger_joint" (docs/robots.md); ur5e.urdf is the
     same arm without the finger links, its gripper given in the problem file. -->
<robot name="ur5e_fingers">
  <link name="world"/>
  <joint name="mount_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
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

  <!-- The fingers: each joint frame is the grasp frame; the pad lies on the joint's outward side,
       so at 0 (closed) the inner faces touch and at 0.0425 they are 0.085 m apart. -->
  <link name="left_finger_link">
    <collision name="left_finger">
      <origin xyz="0 0.005 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="gripper_palm"/>
    <child link="left_finger_link"/>
    <origin xyz="0 0 0.095"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0425" effort="100" velocity="0.15"/>
  </joint>
  <link name="right_finger_link">
    <collision name="right_finger">
      <origin xyz="0 -0.005 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="gripper_palm"/>
    <child link="right_finger_link"/>
    <origin xyz="0 0 0.095"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.0425" effort="100" velocity="0.15"/>
  </joint>
</robot>
