# Position limits with xacro's unit tags; velocity in rad/s, effort in N m
joint_limits:
  shoulder_pan: {max_position: !radians 6.28318530718, max_velocity: 3.15, max_effort: 150.0}
  shoulder_lift: {max_position: !radians 6.28318530718, max_velocity: 3.15, max_effort: 150.0}
  elbow: {max_position: !degrees 180.0, max_velocity: 3.15, max_effort: 150.0}
  wrist_1: {max_position: !radians 6.28318530718, max_velocity: 3.2, max_effort: 28.0}
  wrist_2: {max_position: !radians 6.28318530718, max_velocity: 3.2, max_effort: 28.0}
  wrist_3: {max_position: !radians 6.28318530718, max_velocity: 3.2, max_effort: 28.0}
