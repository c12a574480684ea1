tenon: 1
robots: {count: 2,
  collision_padding: -0.01}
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
