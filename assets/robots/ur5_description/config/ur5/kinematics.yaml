# UR5 joint origins, as Universal Robots' ur_description (pre-2019) writes them, with its
# rounded pi/2 (1.570796325): the same numbers as ../../../ur5.urdf
kinematics:
  shoulder_pan: {x: 0.0, y: 0.0, z: 0.089159, roll: 0.0, pitch: 0.0, yaw: 0.0}
  shoulder_lift: {x: 0.0, y: 0.13585, z: 0.0, roll: 0.0, pitch: 1.570796325, yaw: 0.0}
  elbow: {x: 0.0, y: -0.1197, z: 0.425, roll: 0.0, pitch: 0.0, yaw: 0.0}
  wrist_1: {x: 0.0, y: 0.0, z: 0.39225, roll: 0.0, pitch: 1.570796325, yaw: 0.0}
  wrist_2: {x: 0.0, y: 0.093, z: 0.0, roll: 0.0, pitch: 0.0, yaw: 0.0}
  wrist_3: {x: 0.0, y: 0.0, z: 0.09465, roll: 0.0, pitch: 0.0, yaw: 0.0}
  tool: &tool {x: 0.0, y: 0.0823, z: 0.0}
flange:
  <<: *tool
  yaw: 1.570796325
