# The work cap raised as far as it goes, and a grasp step so fine that one edge of a part needs
# more samples than an axis takes: refused at the grasp step, naming the part.
tenon: 1
discretization: {grasp_step: 1e-8, max_candidates: 1e308}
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
