# A regrasp by construction, realized by a hand-off: the rod's pick and the operation it goes to
# admit disjoint sets of grasps. On its stand a hood covers the rod's -x half, so only its +x
# half can be grasped there; at the join a sleeve encloses its +x half, so only its -x half can.
# No robot can carry it from the stand to the join with one grasp: every plan regrasps it, and
# the execution hands it over from the robot that picked it to a second robot.
tenon: 1
name: forced_handoff
robots: {model: youbot, count: 2}
discretization: {base_distance_step: 0.08, base_yaw_step_deg: 60, grasp_step: 0.04}
parts:
  - name: plate
    shapes:
      - {box: [0.16, 0.012, 0.12]}
  - name: rod
    shapes:
      - {cylinder: {radius: 0.009, length: 0.32}, pose: {rpy_deg: [0, 90, 0]}}
obstacles:
  - {name: rod_stand, shapes: [{box: [0.04, 0.04, 0.16]}], pose: {xyz: [2.0, -2.0, 0.08]}}
  # Over the rod's -x half on the stand: a roof and two walls, 1.6 cm clear of the rod.
  - name: hood
    pose: {xyz: [1.915, -2.0, 0.169]}
    shapes:
      - {box: [0.17, 0.09, 0.01], pose: {xyz: [0, 0, 0.03]}}
      - {box: [0.17, 0.01, 0.07], pose: {xyz: [0, 0.04, 0]}}
      - {box: [0.17, 0.01, 0.07], pose: {xyz: [0, -0.04, 0]}}
  # Around the rod's +x half at the join: roof, floor and two walls.
  - name: sleeve
    pose: {xyz: [1.085, 0.3, 0.30]}
    shapes:
      - {box: [0.17, 0.09, 0.01], pose: {xyz: [0, 0, 0.03]}}
      - {box: [0.17, 0.09, 0.01], pose: {xyz: [0, 0, -0.03]}}
      - {box: [0.17, 0.01, 0.07], pose: {xyz: [0, 0.04, 0]}}
      - {box: [0.17, 0.01, 0.07], pose: {xyz: [0, -0.04, 0]}}
operations:
  - {name: pick_plate, pick: plate, pose: {xyz: [0.0, -2.0, 0.06]}}
  - {name: pick_rod, pick: rod, pose: {xyz: [2.0, -2.0, 0.169]}}
  - name: join
    output: tee
    pose: {xyz: [1.0, 0.0, 0.10]}
    inputs:
      - {assembly: plate, pose: {xyz: [0, 0, 0.06]}}
      - {assembly: rod, pose: {xyz: [0, 0.3, 0.20]}}
