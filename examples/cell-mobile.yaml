# Three mobile manipulators (data/robots/ur5e-mobile/ur5e-mobile.urdf: the UR5e-class arm on an
# omnidirectional platform of 0.96 x 0.79 x 0.30 m) around a table, assembling the small
# rectangular frame of examples/cell-arms.yaml (docs/robots.md).
#
# Table: 1.2 x 0.8 m, its top 0.74 m above the floor. Cell frame: origin on the floor under the
# table's centre, z up. The robots drive on the floor around it; their base placements come from
# the arm's inverse-reachability map, built once and kept in the user cache folder
# (docs/robots.md). The base resolution is coarse (0.15 m, 45 degrees) so that the domains build in
# seconds.
#
# The bars lie on stands on the table. Two corners are joined first, each by two robots; the two
# halves are then joined into the frame at the table's centre. Mobile robots are interchangeable,
# so a robot that picks a bar can carry it into the corner, and one holding a half into the join.
# The optimum is pinned by tests/urdf (CellMobile.ExactOptimum).
tenon: 1
name: cell-mobile
robots:
  model: urdf
  count: 3
  urdf: ../data/robots/ur5e-mobile/ur5e-mobile.urdf
  base_link: base_footprint
  tool_link: tool0
  base: mobile
  # Top speed and turning rate of the platform, for timing motions (tenon execute): 1.1 m/s as the
  # platform class's maker gives it, and 1.0 rad/s, our own choice.
  base_speed: 1.1
  base_yaw_rate: 1.0
  grasp_z: 0.095
  max_gripper_opening: 0.085
  finger_width: 0.02
  finger_thickness: 0.01
  finger_length: 0.05
  ik_restarts: 4
discretization: {grasp_step: 0.06, base_distance_step: 0.15, base_yaw_step_deg: 45}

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
