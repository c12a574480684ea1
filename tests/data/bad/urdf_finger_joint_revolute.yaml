# tests/data/small_arms.yaml with a finger joint that is not prismatic: urdf_finger_joint_revolute.
tenon: 1
name: urdf_finger_joint_revolute
robots:
  model: urdf
  count: 2
  urdf: finger_joint_revolute.urdf
  base_link: base_link
  tool_link: tool0
  base: fixed
  mount_height: 0.75
  mounts:
    - [-0.55, -0.35, 32.5]
    - [0.55, -0.35, 147.5]
  grasp_z: 0.095
  finger_joints: "left_finger_joint right_finger_joint"
  ik_restarts: 16
discretization: {grasp_step: 0.04}

parts:
  - name: long_a
    shapes:
      - {box: [0.30, 0.03, 0.03]}
  - name: short_a
    shapes:
      - {box: [0.03, 0.24, 0.03]}

obstacles:
  - {name: table, shapes: [{box: [1.2, 0.8, 0.74]}], pose: {xyz: [0, 0, 0.37]}}
  - name: stands
    shapes:
      - {box: [0.03, 0.04, 0.02], pose: {xyz: [-0.32, -0.20, 0.75]}}
      - {box: [0.03, 0.04, 0.02], pose: {xyz: [-0.08, -0.20, 0.75]}}
      - {box: [0.04, 0.03, 0.02], pose: {xyz: [0.25, -0.24, 0.75]}}
      - {box: [0.04, 0.03, 0.02], pose: {xyz: [0.25, -0.06, 0.75]}}

operations:
  - {name: pick_long_a, pick: long_a, pose: {xyz: [-0.20, -0.20, 0.775]}}
  - {name: pick_short_a, pick: short_a, pose: {xyz: [0.25, -0.15, 0.775]}}
  - name: corner_a
    output: half_a
    pose: {xyz: [0, -0.10, 0.90]}
    inputs:
      - {assembly: long_a, pose: {xyz: [0, -0.105, 0]}}
      - {assembly: short_a, pose: {xyz: [0.165, 0, 0]}}
