# sparta-bt's description of the PR2 for planning and control (joint names as in pr2.urdf).
urdf: pr2.urdf
base_link: base_footprint
groups:
  torso: [torso_lift_joint]
  right_arm: [r_shoulder_pan_joint, r_shoulder_lift_joint, r_upper_arm_roll_joint, r_elbow_flex_joint,
              r_forearm_roll_joint, r_wrist_flex_joint, r_wrist_roll_joint]
  left_arm: [l_shoulder_pan_joint, l_shoulder_lift_joint, l_upper_arm_roll_joint, l_elbow_flex_joint,
             l_forearm_roll_joint, l_wrist_flex_joint, l_wrist_roll_joint]
arms:
  right: {group: right_arm, tool_frame: r_gripper_tool_frame, gripper: right_gripper}
  left: {group: left_arm, tool_frame: l_gripper_tool_frame, gripper: left_gripper}
grippers:
  right_gripper:
    joint: r_gripper_l_finger_joint            # drives the mimics below
    mimics: [r_gripper_r_finger_joint, r_gripper_l_finger_tip_joint, r_gripper_r_finger_tip_joint]
    open: 0.548                                 # rad of the finger joint
    closed: 0.0
    fingers: [r_gripper_l_finger_tip_link, r_gripper_r_finger_tip_link]
    force: 50.0                                 # N the fingers squeeze with (the bridge's gripper effort)
    friction: 1.0                               # rubber finger pads: holds 2 x 1.0 x 50 = 100 N
  left_gripper:
    joint: l_gripper_l_finger_joint
    mimics: [l_gripper_r_finger_joint, l_gripper_l_finger_tip_joint, l_gripper_r_finger_tip_joint]
    open: 0.548
    closed: 0.0
    fingers: [l_gripper_l_finger_tip_link, l_gripper_r_finger_tip_link]
    force: 50.0
    friction: 1.0
# The tool frame's +x is the approach direction (0.18 m ahead of the palm).
home:
  torso_lift_joint: 0.2
  r_shoulder_pan_joint: -0.9
  r_shoulder_lift_joint: -0.25
  r_upper_arm_roll_joint: -1.2
  r_elbow_flex_joint: -1.9
  r_forearm_roll_joint: 0.0
  r_wrist_flex_joint: -0.6
  r_wrist_roll_joint: 0.0
  l_shoulder_pan_joint: 0.9
  l_shoulder_lift_joint: -0.25
  l_upper_arm_roll_joint: 1.2
  l_elbow_flex_joint: -1.9
  l_forearm_roll_joint: 0.0
  l_wrist_flex_joint: -0.6
  l_wrist_roll_joint: 0.0
# Soft limits: the URDF's safety-controller limits are used where it has them; these margins
# (rad or m) are kept inside the hard limits of joints that have none.
soft_limit_margin: 0.02
# The URDF gives no acceleration or jerk limits; every executed motion keeps to these
# (rad/s^2, rad/s^3; m/s^2, m/s^3 for the torso), ruckig being the last stage of every command.
motion_limits:
  acceleration: {default: 3.0, torso_lift_joint: 0.2}
  jerk: {default: 100.0, torso_lift_joint: 2.0}
# In simulation the torso may move faster than the real PR2's 0.013 m/s (see docs/robot.md).
sim_velocity_scale: {torso_lift_joint: 4.0}
# How demonstrations map onto the robot: which arm stands in for which demonstrated hand, and
# where the demonstrated hand frame sits on the tool frame (the demonstrator's hand frame has
# its z axis along the approach; the tool frame's approach is +x; the hand is 4.5 cm behind
# the fingertips' centre).
demo_hands: {right_hand: right, left_hand: left}
demo_hand_in_tool: {xyz: [-0.045, 0.0, 0.0], rpy: [0.0, 1.5707963267948966, 0.0]}
