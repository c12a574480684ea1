# The chair of examples/chair.yaml with the youBot described by its URDF instead of the built-in
# model: the same parts, operations and obstacles (a test checks that only the robots differ), and
# the same optimum, one regrasp.
# The chair of Dogar et al. (ICRA 2015), Fig. 4, at KUKA youBot scale.
#
# Eight parts: a back panel, two h-shaped side frames, a seat panel and four rods. Three assembly
# operations hold 3, 3 and 4 items; eight single-part operations grasp each part where it lies.
# Ten sequential pairs, so ten potential transfers; four robots.
#
# Chair frame C: origin on the floor under the chair's centre, x across the chair (side frame A at
# -x, side frame B at +x), y forward (the back is at -y), z up. Every part's frame is placed so
# that its pose in the finished chair is a pure translation.
#
# The obstacles make one regrasp necessary, as in the paper: side frame A is presented lying on a
# table with its inner face up, so every grasp on it approaches that face; in the first assembly
# operation a wall stands right beside the chair's open side, so no robot can reach side frame A's
# inner face there. The other nine transfers can all be kept.
tenon: 1
name: chair
robots:
  # The youBot read from its URDF (data/robots/youbot/youbot.urdf) as the generic chain model,
  # with the closed-form youBot's IK and base placements, its gripper and its self-collision pairs.
  model: urdf
  count: 4
  urdf: ../data/robots/youbot/youbot.urdf
  base: mobile
  analytic_ik: youbot
  # The built-in youBot's base speeds, for timing motions (tenon execute); the arm joints' speeds
  # are the URDF's.
  base_speed: 0.8
  base_yaw_rate: 1.0
  base_link: base_link
  tool_link: arm_link_5
  grasp_x: 0.004
  grasp_z: 0.0564
  max_gripper_opening: 0.023
  finger_width: 0.014
  finger_thickness: 0.019
  finger_length: 0.045
  self_collision_pairs: >-
    chassis:arm_link_2 top_cover:arm_link_2 rear_plate:arm_link_2 front_laser:arm_link_2
    chassis:arm_link_3 top_cover:arm_link_3 rear_plate:arm_link_3 front_laser:arm_link_3
    arm_link_0:arm_link_3 arm_link_1:arm_link_3 chassis:arm_link_4 top_cover:arm_link_4
    rear_plate:arm_link_4 front_laser:arm_link_4 arm_link_0:arm_link_4 arm_link_1:arm_link_4
    chassis:arm_link_5 top_cover:arm_link_5 rear_plate:arm_link_5 front_laser:arm_link_5
    arm_link_0:arm_link_5 arm_link_1:arm_link_5 arm_link_2:arm_link_5 chassis:palm top_cover:palm
    rear_plate:palm front_laser:palm arm_link_0:palm arm_link_1:palm arm_link_2:palm
    chassis:finger_left top_cover:finger_left rear_plate:finger_left front_laser:finger_left
    arm_link_0:finger_left arm_link_1:finger_left arm_link_2:finger_left chassis:finger_right
    top_cover:finger_right rear_plate:finger_right front_laser:finger_right
    arm_link_0:finger_right arm_link_1:finger_right arm_link_2:finger_right
floor: {height: 0.0}

parts:
  - name: back
    shapes:
      - {box: [0.24, 0.018, 0.22]}
  - name: side_a
    shapes: &side_frame
      - {name: rear_post, box: [0.012, 0.018, 0.34], pose: {xyz: [0, -0.10, 0.17]}}
      - {name: front_leg, box: [0.012, 0.018, 0.16], pose: {xyz: [0, 0.10, 0.08]}}
      - {name: rail, box: [0.012, 0.182, 0.018], pose: {xyz: [0, 0, 0.15]}}
  - name: side_b
    shapes: *side_frame
  - name: seat
    shapes:
      - {box: [0.24, 0.182, 0.012]}
  - name: rod_back
    shapes: &rod
      - {cylinder: {radius: 0.009, length: 0.24}, pose: {rpy_deg: [0, 90, 0]}}
  - name: rod_front
    shapes: *rod
  - name: rod_front_high
    shapes: *rod
  - name: rod_back_high
    shapes: *rod

obstacles:
  # The wall beside the first assembly operation, 0.15 m from the chair's centre plane on +x.
  - {name: wall, shapes: [{box: [0.05, 1.6, 0.6]}], pose: {xyz: [0.175, 0, 0.3]}}
  # Tables and stands of the pick stations.
  - {name: side_a_table, shapes: [{box: [0.40, 0.28, 0.10]}], pose: {xyz: [1.5, -3.0, 0.05]}}
  - {name: side_b_table, shapes: [{box: [0.40, 0.28, 0.10]}], pose: {xyz: [3.0, -3.0, 0.05]}}
  - {name: seat_stand, shapes: [{box: [0.14, 0.10, 0.16]}], pose: {xyz: [4.5, -3.0, 0.08]}}
  - name: rod_stands
    shapes:
      - {box: [0.03, 0.04, 0.16], pose: {xyz: [5.9, -3.0, 0.08]}}
      - {box: [0.03, 0.04, 0.16], pose: {xyz: [6.1, -3.0, 0.08]}}
      - {box: [0.03, 0.04, 0.16], pose: {xyz: [7.4, -3.0, 0.08]}}
      - {box: [0.03, 0.04, 0.16], pose: {xyz: [7.6, -3.0, 0.08]}}
      - {box: [0.03, 0.04, 0.16], pose: {xyz: [8.9, -3.0, 0.08]}}
      - {box: [0.03, 0.04, 0.16], pose: {xyz: [9.1, -3.0, 0.08]}}
      - {box: [0.03, 0.04, 0.16], pose: {xyz: [10.4, -3.0, 0.08]}}
      - {box: [0.03, 0.04, 0.16], pose: {xyz: [10.6, -3.0, 0.08]}}

operations:
  # Each part grasped where it lies.
  - {name: pick_back, pick: back, pose: {xyz: [0.0, -3.0, 0.11]}}
  # Side frames lie on their tables with the part frame's +x up (inner face of A, outer face of B).
  - {name: pick_side_a, pick: side_a, pose: {xyz: [1.67, -3.0, 0.106], rpy_deg: [0, -90, 0]}}
  - {name: pick_side_b, pick: side_b, pose: {xyz: [3.17, -3.0, 0.106], rpy_deg: [0, -90, 0]}}
  - {name: pick_seat, pick: seat, pose: {xyz: [4.5, -3.0, 0.166]}}
  - {name: pick_rod_back, pick: rod_back, pose: {xyz: [6.0, -3.0, 0.169]}}
  - {name: pick_rod_front, pick: rod_front, pose: {xyz: [7.5, -3.0, 0.169]}}
  - {name: pick_rod_front_high, pick: rod_front_high, pose: {xyz: [9.0, -3.0, 0.169]}}
  - {name: pick_rod_back_high, pick: rod_back_high, pose: {xyz: [10.5, -3.0, 0.169]}}

  # 1: back + side frame A + the lower back rod, beside the wall.
  - name: attach_back
    output: back_frame
    pose: {xyz: [0.0, 0.0, 0.04]}
    inputs:
      - {assembly: back, pose: {xyz: [0, -0.10, 0.28]}}
      - {assembly: side_a, pose: {xyz: [-0.126, 0, 0]}}
      - {assembly: rod_back, pose: {xyz: [0, -0.10, 0.07]}}
  # 2: that + the seat + the lower front rod.
  - name: attach_seat
    output: seat_frame
    pose: {xyz: [2.5, 0.0, 0.04]}
    inputs:
      - {assembly: back_frame}
      - {assembly: seat, pose: {xyz: [0, 0, 0.165]}}
      - {assembly: rod_front, pose: {xyz: [0, 0.10, 0.07]}}
  # 3: that + side frame B + the two upper rods.
  - name: attach_side
    output: chair
    pose: {xyz: [5.0, 0.0, 0.04]}
    inputs:
      - {assembly: seat_frame}
      - {assembly: side_b, pose: {xyz: [0.126, 0, 0]}}
      - {assembly: rod_front_high, pose: {xyz: [0, 0.10, 0.125]}}
      - {assembly: rod_back_high, pose: {xyz: [0, -0.10, 0.125]}}
