# small_pair.yaml with a robot read from a URDF: urdf_mesh_is_dev_zero: a link mesh is a device.
tenon: 1
name: small_pair
robots: {model: urdf, count: 2, urdf: mesh_dev_zero.urdf, tool_link: tool}
discretization: {base_distance_step: 0.08, base_yaw_step_deg: 60, grasp_step: 0.08}
parts:
  - name: plate
    shapes:
      - {box: [0.16, 0.012, 0.12]}
  - name: rod
    shapes:
      - {cylinder: {radius: 0.009, length: 0.20}, pose: {rpy_deg: [0, 90, 0]}}
obstacles:
  - {name: rod_stand, shapes: [{box: [0.04, 0.04, 0.16]}], pose: {xyz: [2.0, -2.0, 0.08]}}
operations:
  - {name: pick_plate, pick: plate, pose: {xyz: [0.0, -2.0, 0.06]}}
  - {name: pick_rod, pick: rod, pose: {xyz: [2.0, -2.0, 0.169]}}
  - name: join
    output: tee
    pose: {xyz: [1.0, 0.0, 0.10]}
    inputs:
      - {assembly: plate, pose: {xyz: [0, 0, 0.06]}}
      - {assembly: rod, pose: {xyz: [0, 0.015, 0.20]}}
