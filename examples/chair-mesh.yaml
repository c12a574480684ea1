# The chair of examples/chair.yaml with its parts as triangle meshes (STL, in millimetres), written
# by scripts/make-chair-meshes.py from the same dimensions; every grasp is generated on the
# meshes. The back panel has a round hand hole through its thickness, which boxes and cylinders
# cannot describe; the rods are 16-sided prisms. Same robots, obstacles and operations as the
# chair, and the same optimum: one regrasp.
#
# Chair frame C: origin on the floor under the chair's centre, x across the chair (side frame A at
# -x, side frame B at +x), y forward (the back is at -y), z up. Every part's frame is placed so
# that its pose in the finished chair is a pure translation.
tenon: 1
name: chair-mesh
robots: {model: youbot, count: 4, max_gripper_opening: 0.023}
floor: {height: 0.0}

parts:
  - name: back
    shapes:
      - {mesh: {file: meshes/back_with_hole.stl, scale: 0.001}}
  - name: side_a
    shapes: &side_frame
      - {name: rear_post, mesh: {file: meshes/rear_post.stl, scale: 0.001}, pose: {xyz: [0, -0.10, 0.17]}}
      - {name: front_leg, mesh: {file: meshes/front_leg.stl, scale: 0.001}, pose: {xyz: [0, 0.10, 0.08]}}
      - {name: rail, mesh: {file: meshes/rail.stl, scale: 0.001}, pose: {xyz: [0, 0, 0.15]}}
  - name: side_b
    shapes: *side_frame
  - name: seat
    shapes:
      - {mesh: {file: meshes/seat.stl, scale: 0.001}}
  - name: rod_back
    shapes: &rod
      - {mesh: {file: meshes/rod.stl, scale: 0.001}, pose: {rpy_deg: [0, 90, 0]}}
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
