# small_tight.yaml with a regrasp cost per input: collisions force one regrasp, and the costs
# decide which one is cheapest (the weighted exactness tests).
tenon: 1
name: small_tight_weighted
robots: {model: youbot, count: 3}
discretization: {base_distance_step: 0.08, base_yaw_step_deg: 60, grasp_step: 0.06}
parts:
  - name: rod_1
    shapes: &rod
      - {cylinder: {radius: 0.009, length: 0.14}, pose: {rpy_deg: [0, 90, 0]}}
  - name: rod_2
    shapes: *rod
  - name: rod_3
    shapes: *rod
obstacles:
  - {name: stand_1, shapes: [{box: [0.04, 0.04, 0.16]}], pose: {xyz: [0.0, -2.0, 0.08]}}
  - {name: stand_2, shapes: [{box: [0.04, 0.04, 0.16]}], pose: {xyz: [1.5, -2.0, 0.08]}}
  - {name: stand_3, shapes: [{box: [0.04, 0.04, 0.16]}], pose: {xyz: [3.0, -2.0, 0.08]}}
operations:
  - {name: pick_rod_1, pick: rod_1, pose: {xyz: [0.0, -2.0, 0.169]}}
  - {name: pick_rod_2, pick: rod_2, pose: {xyz: [1.5, -2.0, 0.169]}}
  - {name: pick_rod_3, pick: rod_3, pose: {xyz: [3.0, -2.0, 0.169]}}
  - name: bundle
    output: bundle
    pose: {xyz: [1.5, 0.0, 0.20]}
    inputs:
      - {assembly: rod_1, pose: {xyz: [0, -0.04, 0]}, regrasp_cost: 2.5}
      - {assembly: rod_2, pose: {xyz: [0, 0, 0.03]}, regrasp_cost: 0.75}
      - {assembly: rod_3, pose: {xyz: [0, 0.04, 0]}, regrasp_cost: 1.5}
