# A robot enclosed by the structure it helps build (the failure of Dogar et al., ICRA 2015,
# Fig. 7): a pen of three walls, whose open side the gate closes. One robot holds the gate from
# outside; the other holds the latch, fixed to the gate's inner face, from inside the pen. Every
# configuration is valid, yet once the gate is in place the robot inside cannot get out.
tenon: 1
name: trapped_pen
robots: {model: youbot, count: 2}
discretization: {base_distance_step: 0.04, base_yaw_step_deg: 20, grasp_step: 0.04}
parts:
  - name: gate
    shapes: [{box: [0.9, 0.018, 0.2]}]
  - name: latch
    shapes: [{box: [0.018, 0.08, 0.08]}]
obstacles:
  - {name: pen_left, shapes: [{box: [0.05, 1.7, 0.5]}], pose: {xyz: [-0.575, 0.85, 0.25]}}
  - {name: pen_right, shapes: [{box: [0.05, 1.7, 0.5]}], pose: {xyz: [0.575, 0.85, 0.25]}}
  - {name: pen_back, shapes: [{box: [1.2, 0.05, 0.5]}], pose: {xyz: [0, 1.725, 0.25]}}
  - {name: gate_stand, shapes: [{box: [1.0, 0.1, 0.02]}], pose: {xyz: [2.0, -2.0, 0.01]}}
  - {name: latch_stand, shapes: [{box: [0.06, 0.06, 0.1]}], pose: {xyz: [-2.0, -2.0, 0.05]}}
operations:
  - {name: pick_gate, pick: gate, pose: {xyz: [2.0, -2.0, 0.12]}}
  - {name: pick_latch, pick: latch, pose: {xyz: [-2.0, -2.0, 0.14]}}
  - name: close_pen
    output: closed_pen
    pose: {xyz: [0, 0, 0.12]}
    inputs:
      - {assembly: gate}
      - {assembly: latch, pose: {xyz: [0, 0.049, 0]}}
