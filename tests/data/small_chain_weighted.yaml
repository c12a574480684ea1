# small_chain.yaml with regrasp costs: a heavy tee costs 4 to put down, the plate nothing, the
# rod the default 1 (the weighted exactness tests).
tenon: 1
name: small_chain_weighted
robots: {model: youbot, count: 2}
discretization: {base_distance_step: 0.08, base_yaw_step_deg: 60, grasp_step: 0.08}
parts:
  - name: plate
    shapes:
      - {box: [0.16, 0.012, 0.12]}
  - name: rod_a
    shapes: &rod
      - {cylinder: {radius: 0.009, length: 0.20}, pose: {rpy_deg: [0, 90, 0]}}
  - name: rod_b
    shapes: *rod
obstacles:
  - {name: rod_stand, shapes: [{box: [0.04, 0.04, 0.16]}], pose: {xyz: [2.0, -2.0, 0.08]}}
operations:
  - {name: pick_plate, pick: plate, pose: {xyz: [0.0, -2.0, 0.16], rpy_deg: [0, 0, 90]}}
  - {name: pick_rod_a, pick: rod_a, pose: {xyz: [2.0, -2.0, 0.169]}}
  - name: join
    output: tee
    pose: {xyz: [1.0, 0.0, 0.10]}
    inputs:
      - {assembly: plate, pose: {xyz: [0, 0, 0.06]}, regrasp_cost: 0}
      - {assembly: rod_a, pose: {xyz: [0, 0.015, 0.20]}}
  - name: add_rod
    output: frame
    pose: {xyz: [3.0, 0.0, 0.10]}
    inputs:
      - {assembly: tee, regrasp_cost: 4}
      - {assembly: rod_b, pose: {xyz: [0, 0, 0.26]}}
