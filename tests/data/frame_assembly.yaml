# A panel joined to an h-shaped side frame, then a dowel and a block added: four parts, two
# picks, two assembly operations. Used by the io tests; every field below is documented in
# docs/problem-format.md.
tenon: 1
name: frame
robots: {model: youbot, count: 3, max_gripper_opening: 0.023, hardware_joint_limits: false}
floor: {height: 0.0}
discretization: {base_distance_step: 0.02, base_yaw_step_deg: 10, grasp_step: 0.01}
parts:
  - name: panel
    shapes:
      - {box: [0.30, 0.012, 0.25]}
  - name: side
    shapes:
      - {name: front_leg, box: [0.02, 0.02, 0.40], pose: {xyz: [-0.15, 0, 0]}}
      - {name: back_leg, box: [0.02, 0.02, 0.40], pose: {xyz: [0.15, 0, 0]}}
      - {name: rail, box: [0.28, 0.02, 0.02]}
  - name: dowel
    shapes:
      - {cylinder: {radius: 0.008, length: 0.2}, pose: {rpy_deg: [0, 90, 0]}}
  - name: block
    shapes:
      - {mesh: {file: block_15mm.stl, scale: 0.001}}
    grasps:
      # from above (G's z points down), closing across the block's y
      - {pose: {xyz: [0, 0, 0.02], quaternion: [0, 1, 0, 0]}}
obstacles:
  - name: shelf
    shapes: [{box: [0.5, 0.3, 0.02]}, {name: knob, sphere: {radius: 0.02}, pose: {xyz: [0.2, 0.12, 0.03]}}]
    pose: {xyz: [1.0, 0, 0.3]}
operations:
  # Listed before the picks it needs: loading orders operations so inputs come first.
  - name: attach_side
    output: panel_side
    pose: {xyz: [0.5, 0.5, 0.3], rpy_deg: [0, 0, 90]}
    inputs:
      - {assembly: panel}
      - {assembly: side, pose: {xyz: [0, 0.016, 0]}}
  - {name: pick_panel, pick: panel, pose: {xyz: [0, 1, 0.125]}}
  - {name: pick_side, pick: side, pose: {xyz: [1, 1, 0.2], rpy: [0, 0, 1.5707963267948966]}}
  - name: insert_dowel
    output: frame_done
    pose: {xyz: [0.5, 0.5, 0.4]}
    inputs:
      - {assembly: panel_side}
      - {assembly: dowel, pose: {xyz: [0, 0, 0.15]}}
      - {assembly: block, pose: {xyz: [0, 0.1, 0.15]}}
