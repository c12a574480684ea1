# A regrasp no hand-off can realize: a rod only 4 cm long, which its pick lets a gripper take
# from above only (it lies balanced on a thin pin, so no finger gets under it) and the join from
# the side only (a roof 6 cm over it). Every plan regrasps it, and the second gripper would have
# to close on the very spot the first one holds, in any pose of the rod.
tenon: 1
name: unrealizable_handoff
robots: {model: youbot, count: 2}
discretization: {base_distance_step: 0.08, base_yaw_step_deg: 60, grasp_step: 0.04}
parts:
  - name: plate
    shapes:
      - {box: [0.16, 0.012, 0.12]}
  - name: rod
    shapes:
      - {cylinder: {radius: 0.009, length: 0.04}, pose: {rpy_deg: [0, 90, 0]}}
obstacles:
  - {name: rod_pin, shapes: [{box: [0.01, 0.01, 0.16]}], pose: {xyz: [2.0, -2.0, 0.08]}}
  - {name: roof, shapes: [{box: [0.2, 0.2, 0.01]}], pose: {xyz: [1.0, 0.3, 0.375]}}
operations:
  - {name: pick_plate, pick: plate, pose: {xyz: [0.0, -2.0, 0.06]}}
  - {name: pick_rod, pick: rod, pose: {xyz: [2.0, -2.0, 0.169]}}
  - name: join
    output: tee
    pose: {xyz: [1.0, 0.0, 0.10]}
    inputs:
      - {assembly: plate, pose: {xyz: [0, 0, 0.06]}}
      - {assembly: rod, pose: {xyz: [0, 0.3, 0.20]}}
