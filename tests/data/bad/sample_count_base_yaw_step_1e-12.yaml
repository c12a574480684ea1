tenon: 1
discretization: {base_yaw_step_deg: 1e-12}
robots: {model: youbot, count: 2}
parts:
  - {name: bar, shapes: [{box: [0.3, 0.02, 0.02]}]}
  - {name: rod, shapes: [{box: [0.3, 0.02, 0.02]}]}
operations:
  - {name: pick_bar, pick: bar, pose: {xyz: [0, 0, 0.01]}}
  - name: join
    output: frame
    inputs:
      - {assembly: bar, pose: {xyz: [0, 0, 0.3]}}
      - {assembly: rod, pose: {xyz: [0, 0.1, 0.3]}}
