# Talos (PAL Robotics): 1.75 m, 90 kg in this model, joint torque sensors; a person's size. The
# reduced model of example-robot-data (the robots extra): 6-DoF legs, a 2-DoF torso (torso_1 yaw,
# torso_2 pitch), a 2-DoF head, 7-DoF arms and one joint per gripper. Pitch axes are +y, so
# torso_2_joint > 0 bends the trunk forward, as on JVRC-1. Its shoulders have no pitch joint of a
# hanging arm (arm_*_1 turns about the vertical): when the trunk bends, the elbows bend as much
# and the forearms hang.
name: Talos
provider: example-robot-data
urdf: cmeel.prefix/share/example-robot-data/robots/talos_data/robots/talos_reduced.urdf
# Its meshes are package://example-robot-data/robots/talos_data/meshes/...
package_dirs: {example-robot-data: cmeel.prefix/share/example-robot-data}
joint_groups:
  right_leg: [leg_right_1_joint, leg_right_2_joint, leg_right_3_joint, leg_right_4_joint, leg_right_5_joint, leg_right_6_joint]
  left_leg: [leg_left_1_joint, leg_left_2_joint, leg_left_3_joint, leg_left_4_joint, leg_left_5_joint, leg_left_6_joint]
  waist: [torso_1_joint, torso_2_joint]
  neck: [head_1_joint, head_2_joint]
  right_arm: [arm_right_1_joint, arm_right_2_joint, arm_right_3_joint, arm_right_4_joint, arm_right_5_joint, arm_right_6_joint, arm_right_7_joint]
  left_arm: [arm_left_1_joint, arm_left_2_joint, arm_left_3_joint, arm_left_4_joint, arm_left_5_joint, arm_left_6_joint, arm_left_7_joint]
  right_hand: [gripper_right_joint]
  left_hand: [gripper_left_joint]
frames:
  base: base_link
  pelvis: base_link
  trunk: torso_2_link
  # Talos's own IMU (imu_link) is on torso_2 and upside down; exobench's estimators read an IMU
  # on the base (the pelvis), so the simulated one sits at base_link's origin.
  imu_accelerometer: base_link
  imu_gyrometer: base_link
  right_ft_sensor: leg_right_6_link
  left_ft_sensor: leg_left_6_link
  right_wrist: arm_right_7_link
  left_wrist: arm_left_7_link
  right_thigh: leg_right_3_link
  left_thigh: leg_left_3_link
soles:
  right: {link: leg_right_6_link}
  left: {link: leg_left_6_link}
legs:
  right: {hip: leg_right_3_joint, knee: leg_right_4_joint, ankle: leg_right_5_joint}
  left: {hip: leg_left_3_joint, knee: leg_left_4_joint, ankle: leg_left_5_joint}
# Arms beside the body, slightly away from the thighs, elbows a little bent.
standing_joints_rad: {arm_right_2_joint: -0.15, arm_left_2_joint: 0.15, arm_right_4_joint: -0.3, arm_left_4_joint: -0.3}
postures:
  stand: {knee_rad: 0.5}
  bent: {knee_rad: 1.0, waist_pitch_rad: 0.7}  # torso_2 bends 0.785 rad at most
  lift_start: {knee_rad: 1.0, pelvis_pitch_rad: 0.15, waist_pitch_rad: 0.75}
waist_pitch_joint: torso_2_joint
arm_pitch_joints: [arm_right_4_joint, arm_left_4_joint]  # the elbows: the forearms hang
servo_gains:
  right_leg: {kp_Nm_per_rad: 4500.0, kd_Nms_per_rad: 45.0}
  left_leg: {kp_Nm_per_rad: 4500.0, kd_Nms_per_rad: 45.0}
  waist: {kp_Nm_per_rad: 4500.0, kd_Nms_per_rad: 45.0}
  right_arm: {kp_Nm_per_rad: 1000.0, kd_Nms_per_rad: 10.0}
  left_arm: {kp_Nm_per_rad: 1000.0, kd_Nms_per_rad: 10.0}
  neck: {kp_Nm_per_rad: 300.0, kd_Nms_per_rad: 3.0}
  right_hand: {kp_Nm_per_rad: 50.0, kd_Nms_per_rad: 0.5}
  left_hand: {kp_Nm_per_rad: 50.0, kd_Nms_per_rad: 0.5}
# Where the markers of the Plug-in-Gait-like set (the synthetic subject's, Vicon's names) sit: link
# frames and starting offsets in them [m], carried over from JVRC-1's limb by limb (at the same
# fraction along each limb, off it by as much scaled to the limb's length; on the trunk, pelvis,
# feet from the shoulders, hips and soles, scaled to the robot's height; on the head within its
# mesh's box). The morphing's
# identification moves the offsets (docs/retarget.md).
landmarks:
  C7: {link: torso_2_link, offset_m: [-0.079, 0.000, 0.373]}
  T10: {link: torso_2_link, offset_m: [-0.121, 0.000, 0.142]}
  CLAV: {link: torso_2_link, offset_m: [0.089, 0.000, 0.310]}
  STRN: {link: torso_2_link, offset_m: [0.142, 0.000, 0.142]}
  RBAK: {link: torso_2_link, offset_m: [-0.121, -0.084, 0.247]}
  RASI: {link: base_link, offset_m: [0.075, -0.105, -0.218]}
  RPSI: {link: base_link, offset_m: [-0.125, -0.042, -0.187]}
  RSHO: {link: torso_2_link, offset_m: [0.005, -0.294, 0.331]}
  RFHD: {link: head_2_link, offset_m: [0.082, -0.048, 0.204]}
  RBHD: {link: head_2_link, offset_m: [-0.077, -0.048, 0.195]}
  RUPA: {link: arm_right_3_link, offset_m: [-0.018, -0.045, -0.154]}
  RELB: {link: arm_right_3_link, offset_m: [0.016, -0.045, -0.273]}
  RFRM: {link: arm_right_4_link, offset_m: [-0.008, -0.044, -0.133]}
  RWRA: {link: arm_right_5_link, offset_m: [0.031, -0.000, -0.002]}
  RWRB: {link: arm_right_5_link, offset_m: [-0.031, -0.000, 0.002]}
  RFIN: {link: arm_right_7_link, offset_m: [-0.007, 0.000, -0.126]}
  RTHI: {link: leg_right_3_link, offset_m: [0.030, -0.078, -0.194]}
  RKNE: {link: leg_right_3_link, offset_m: [0.019, -0.059, -0.379]}
  RTIB: {link: leg_right_4_link, offset_m: [-0.000, -0.054, -0.164]}
  RANK: {link: leg_right_4_link, offset_m: [0.000, -0.045, -0.325]}
  RHEE: {link: leg_right_6_link, offset_m: [-0.103, -0.000, -0.068]}
  RTOE: {link: leg_right_6_link, offset_m: [0.081, -0.000, -0.052]}
  LASI: {link: base_link, offset_m: [0.075, 0.105, -0.218]}
  LPSI: {link: base_link, offset_m: [-0.125, 0.042, -0.187]}
  LSHO: {link: torso_2_link, offset_m: [0.005, 0.294, 0.331]}
  LFHD: {link: head_2_link, offset_m: [0.082, 0.048, 0.204]}
  LBHD: {link: head_2_link, offset_m: [-0.077, 0.048, 0.195]}
  LUPA: {link: arm_left_3_link, offset_m: [-0.018, 0.045, -0.154]}
  LELB: {link: arm_left_3_link, offset_m: [0.016, 0.045, -0.273]}
  LFRM: {link: arm_left_4_link, offset_m: [-0.008, 0.044, -0.133]}
  LWRA: {link: arm_left_5_link, offset_m: [0.031, 0.000, -0.002]}
  LWRB: {link: arm_left_5_link, offset_m: [-0.031, 0.000, 0.002]}
  LFIN: {link: arm_left_7_link, offset_m: [-0.007, -0.000, -0.126]}
  LTHI: {link: leg_left_3_link, offset_m: [0.030, 0.078, -0.194]}
  LKNE: {link: leg_left_3_link, offset_m: [0.019, 0.059, -0.379]}
  LTIB: {link: leg_left_4_link, offset_m: [-0.000, 0.054, -0.164]}
  LANK: {link: leg_left_4_link, offset_m: [-0.000, 0.045, -0.325]}
  LHEE: {link: leg_left_6_link, offset_m: [-0.103, -0.000, -0.068]}
  LTOE: {link: leg_left_6_link, offset_m: [0.081, -0.000, -0.052]}
# The morphing's segments: the joints whose placements one scale factor stretches.
morph_segments:
  pelvis: [leg_right_1_joint, leg_left_1_joint, torso_1_joint]
  thigh: [leg_right_4_joint, leg_left_4_joint]
  shank: [leg_right_5_joint, leg_left_5_joint]
  trunk: [arm_right_1_joint, arm_left_1_joint, head_1_joint]
  upper_arm: [arm_right_4_joint, arm_left_4_joint]
  forearm: [arm_right_5_joint, arm_left_5_joint]
