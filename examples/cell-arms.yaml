# A cell of four fixed UR5e-class arms (data/robots/ur5e/ur5e.urdf) around a table, assembling a
# small rectangular frame of four bars (docs/robots.md).
#
# Table: 1.2 x 0.8 m, its top 0.74 m above the floor; the arms stand on 1 cm adapter plates at the
# table's corners (mount_height 0.75), each turned toward the table's centre. Cell frame: origin on
# the floor under the table's centre, z up.
#
# The bars lie on stands on the table, one in front of each arm. Two corners are joined first,
# each by two arms; the two halves are then joined into the frame at the table's centre. A
# fixed arm keeps its grasp into the next operation only as the same arm, so a bar picked by one
# arm and assembled by another is a regrasp. The optimum is pinned by tests/urdf
# (CellArms.ExactOptimum).
tenon: 1
name: cell-arms
robots:
  model: urdf
  count: 4
  urdf: ../data/robots/ur5e/ur5e.urdf
  base_link: base_link
  tool_link: tool0
  base: fixed
  mount_height: 0.75
  mounts:  # [x, y, yaw_deg] of each arm's base on the floor plane
    - [-0.55, -0.35, 32.5]
    - [0.55, -0.35, 147.5]
    - [0.55, 0.35, -147.5]
    - [-0.55, 0.35, -32.5]
  grasp_z: 0.095
  max_gripper_opening: 0.085
  finger_width: 0.02
  finger_thickness: 0.01
  finger_length: 0.05
  ik_restarts: 16
discretization: {grasp_step: 0.04}

parts:
  - name: long_a
    shapes: &long_bar
      - {box: [0.30, 0.03, 0.03]}
  - name: long_b
    shapes: *long_bar
  - name: short_a
    shapes: &short_bar
      - {box: [0.03, 0.24, 0.03]}
  - name: short_b
    shapes: *short_bar

obstacles:
  - {name: table, shapes: [{box: [1.2, 0.8, 0.74]}], pose: {xyz: [0, 0, 0.37]}}
  # Each bar rests on two 2 cm stands near its ends, so that fingers can close around it.
  - name: stands
    shapes:
      - {box: [0.03, 0.04, 0.02], pose: {xyz: [-0.32, -0.20, 0.75]}}
      - {box: [0.03, 0.04, 0.02], pose: {xyz: [-0.08, -0.20, 0.75]}}
      - {box: [0.04, 0.03, 0.02], pose: {xyz: [0.25, -0.24, 0.75]}}
      - {box: [0.04, 0.03, 0.02], pose: {xyz: [0.25, -0.06, 0.75]}}
      - {box: [0.03, 0.04, 0.02], pose: {xyz: [0.32, 0.20, 0.75]}}
      - {box: [0.03, 0.04, 0.02], pose: {xyz: [0.08, 0.20, 0.75]}}
      - {box: [0.04, 0.03, 0.02], pose: {xyz: [-0.25, 0.24, 0.75]}}
      - {box: [0.04, 0.03, 0.02], pose: {xyz: [-0.25, 0.06, 0.75]}}

operations:
  # Each bar where it lies on its stands, in front of an arm.
  - {name: pick_long_a, pick: long_a, pose: {xyz: [-0.20, -0.20, 0.775]}}
  - {name: pick_short_a, pick: short_a, pose: {xyz: [0.25, -0.15, 0.775]}}
  - {name: pick_long_b, pick: long_b, pose: {xyz: [0.20, 0.20, 0.775]}}
  - {name: pick_short_b, pick: short_b, pose: {xyz: [-0.25, 0.15, 0.775]}}
  # Two corners, held in the air above the table. Every input is placed in the frame's own
  # coordinates (origin at its centre): long bars along x at y = -+0.105, short bars along y
  # against the long bars' ends at x = +-0.165.
  - name: corner_a
    output: half_a
    pose: {xyz: [0, -0.10, 0.90]}
    inputs:
      - {assembly: long_a, pose: {xyz: [0, -0.105, 0]}}
      - {assembly: short_a, pose: {xyz: [0.165, 0, 0]}}
  - name: corner_b
    output: half_b
    pose: {xyz: [0, 0.10, 0.90]}
    inputs:
      - {assembly: long_b, pose: {xyz: [0, 0.105, 0]}}
      - {assembly: short_b, pose: {xyz: [-0.165, 0, 0]}}
  # The frame: the two halves joined.
  - name: join
    output: frame
    pose: {xyz: [0, 0, 0.90]}
    inputs:
      - {assembly: half_a}
      - {assembly: half_b}
