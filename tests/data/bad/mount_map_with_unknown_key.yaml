# Two fixed UR5e-class arms with a malformed mount: mount_map_with_unknown_key.
tenon: 1
name: mount_map_with_unknown_key
robots:
  model: urdf
  count: 2
  urdf: ../../../data/robots/ur5e/ur5e.urdf
  base: fixed
  mounts:
    - {x: -0.4, y: 0, yaw_deg: 0}
    - {x: 0.4, y: 0, yaw: 3.14}
discretization: {base_distance_step: 0.08, base_yaw_step_deg: 60, grasp_step: 0.08}
parts:
  - name: plate
    shapes:
      - {box: [0.16, 0.012, 0.12]}
  - name: rod
    shapes:
      - {cylinder: {radius: 0.009, length: 0.20}, pose: {rpy_deg: [0, 90, 0]}}
operations:
  - {name: pick_plate, pick: plate, pose: {xyz: [0.0, -0.5, 0.06]}}
  - {name: pick_rod, pick: rod, pose: {xyz: [0.5, -0.5, 0.01]}}
  - name: join
    output: tee
    pose: {xyz: [0.3, 0.0, 0.30]}
    inputs:
      - {assembly: plate, pose: {xyz: [0, 0, 0.06]}}
      - {assembly: rod, pose: {xyz: [0, 0.015, 0.20]}}
