# Unitree G1, 29 DoF (revision 1.0): 1.3 m, 33 kg, the most common research humanoid today. From
# example-robot-data (the robots extra): 6-DoF legs, a 3-DoF waist, 7-DoF arms, no hands. Pitch
# axes are +y, so waist_pitch_joint > 0 bends the trunk forward, as on JVRC-1; the waist bends
# 0.52 rad at most, so the bent postures pitch the pelvis too. Elbow 0 holds the forearm level:
# the arms hang at about 1.5 rad.
name: G1
provider: example-robot-data
urdf: cmeel.prefix/share/example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf
# Its meshes are package://example-robot-data/robots/g1_description/meshes/...
package_dirs: {example-robot-data: cmeel.prefix/share/example-robot-data}
joint_groups:
  right_leg: [right_hip_pitch_joint, right_hip_roll_joint, right_hip_yaw_joint, right_knee_joint, right_ankle_pitch_joint, right_ankle_roll_joint]
  left_leg: [left_hip_pitch_joint, left_hip_roll_joint, left_hip_yaw_joint, left_knee_joint, left_ankle_pitch_joint, left_ankle_roll_joint]
  waist: [waist_yaw_joint, waist_roll_joint, waist_pitch_joint]
  right_arm: [right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint, right_elbow_joint, right_wrist_roll_joint, right_wrist_pitch_joint, right_wrist_yaw_joint]
  left_arm: [left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint, left_elbow_joint, left_wrist_roll_joint, left_wrist_pitch_joint, left_wrist_yaw_joint]
frames:
  base: pelvis
  pelvis: pelvis
  trunk: torso_link
  imu_accelerometer: imu_in_pelvis
  imu_gyrometer: imu_in_pelvis
  right_ft_sensor: right_ankle_roll_link
  left_ft_sensor: left_ankle_roll_link
  right_wrist: right_wrist_yaw_link
  left_wrist: left_wrist_yaw_link
  right_thigh: right_hip_yaw_link
  left_thigh: left_hip_yaw_link
soles:
  right: {link: right_ankle_roll_link}
  left: {link: left_ankle_roll_link}
legs:
  right: {hip: right_hip_pitch_joint, knee: right_knee_joint, ankle: right_ankle_pitch_joint}
  left: {hip: left_hip_pitch_joint, knee: left_knee_joint, ankle: left_ankle_pitch_joint}
standing_joints_rad: {right_shoulder_roll_joint: -0.3, left_shoulder_roll_joint: 0.3, right_elbow_joint: 1.25, left_elbow_joint: 1.25}
postures:
  stand: {knee_rad: 0.4}
  bent: {knee_rad: 1.0, pelvis_pitch_rad: 0.35, waist_pitch_rad: 0.45}
  lift_start: {knee_rad: 1.0, pelvis_pitch_rad: 0.45, waist_pitch_rad: 0.45}
waist_pitch_joint: waist_pitch_joint
arm_pitch_joints: [right_shoulder_pitch_joint, left_shoulder_pitch_joint]
servo_gains:
  right_leg: {kp_Nm_per_rad: 1000.0, kd_Nms_per_rad: 10.0}
  left_leg: {kp_Nm_per_rad: 1000.0, kd_Nms_per_rad: 10.0}
  waist: {kp_Nm_per_rad: 1000.0, kd_Nms_per_rad: 10.0}
  right_arm: {kp_Nm_per_rad: 300.0, kd_Nms_per_rad: 3.0}
  left_arm: {kp_Nm_per_rad: 300.0, kd_Nms_per_rad: 3.0}
# Where the markers of the Plug-in-Gait-like set (the synthetic subject's, Vicon's names) sit: link
# frames and starting offsets in them [m], carried over from JVRC-1's limb by limb (at the same
# fraction along each limb, off it by as much scaled to the limb's length; on the trunk, pelvis,
# feet from the shoulders, hips and soles, scaled to the robot's height; on the head within its
# mesh's box). The morphing's
# identification moves the offsets (docs/retarget.md).
landmarks:
  C7: {link: torso_link, offset_m: [-0.060, 0.000, 0.317]}
  T10: {link: torso_link, offset_m: [-0.092, 0.000, 0.141]}
  CLAV: {link: torso_link, offset_m: [0.068, 0.000, 0.269]}
  STRN: {link: torso_link, offset_m: [0.108, 0.000, 0.141]}
  RBAK: {link: torso_link, offset_m: [-0.092, -0.064, 0.221]}
  RASI: {link: pelvis, offset_m: [0.072, -0.080, -0.063]}
  RPSI: {link: pelvis, offset_m: [-0.080, -0.032, -0.039]}
  RSHO: {link: torso_link, offset_m: [0.004, -0.141, 0.285]}
  RFHD: {link: head_link, offset_m: [0.051, -0.039, 0.448]}
  RBHD: {link: head_link, offset_m: [-0.049, -0.039, 0.439]}
  RUPA: {link: right_shoulder_yaw_link, offset_m: [-0.011, -0.027, 0.000]}
  RELB: {link: right_shoulder_yaw_link, offset_m: [0.013, -0.030, -0.080]}
  RFRM: {link: right_elbow_link, offset_m: [0.050, -0.018, -0.004]}
  RWRA: {link: right_wrist_roll_link, offset_m: [0.039, 0.000, 0.024]}
  RWRB: {link: right_wrist_roll_link, offset_m: [0.037, -0.000, -0.024]}
  RFIN: {link: right_wrist_yaw_link, offset_m: [0.095, -0.001, -0.005]}
  RTHI: {link: right_hip_yaw_link, offset_m: [-0.022, -0.045, -0.008]}
  RKNE: {link: right_hip_yaw_link, offset_m: [-0.060, -0.054, -0.171]}
  RTIB: {link: right_knee_link, offset_m: [-0.000, -0.050, -0.151]}
  RANK: {link: right_knee_link, offset_m: [0.000, -0.042, -0.300]}
  RHEE: {link: right_ankle_roll_link, offset_m: [-0.053, -0.000, -0.005]}
  RTOE: {link: right_ankle_roll_link, offset_m: [0.120, -0.000, 0.007]}
  LASI: {link: pelvis, offset_m: [0.072, 0.080, -0.063]}
  LPSI: {link: pelvis, offset_m: [-0.080, 0.032, -0.039]}
  LSHO: {link: torso_link, offset_m: [0.004, 0.141, 0.285]}
  LFHD: {link: head_link, offset_m: [0.051, 0.040, 0.448]}
  LBHD: {link: head_link, offset_m: [-0.049, 0.040, 0.439]}
  LUPA: {link: left_shoulder_yaw_link, offset_m: [-0.011, 0.027, 0.000]}
  LELB: {link: left_shoulder_yaw_link, offset_m: [0.013, 0.030, -0.080]}
  LFRM: {link: left_elbow_link, offset_m: [0.050, 0.018, -0.004]}
  LWRA: {link: left_wrist_roll_link, offset_m: [0.039, -0.000, 0.024]}
  LWRB: {link: left_wrist_roll_link, offset_m: [0.037, 0.000, -0.024]}
  LFIN: {link: left_wrist_yaw_link, offset_m: [0.095, 0.001, -0.005]}
  LTHI: {link: left_hip_yaw_link, offset_m: [-0.022, 0.045, -0.008]}
  LKNE: {link: left_hip_yaw_link, offset_m: [-0.060, 0.054, -0.171]}
  LTIB: {link: left_knee_link, offset_m: [-0.000, 0.050, -0.151]}
  LANK: {link: left_knee_link, offset_m: [0.000, 0.042, -0.300]}
  LHEE: {link: left_ankle_roll_link, offset_m: [-0.053, 0.000, -0.005]}
  LTOE: {link: left_ankle_roll_link, offset_m: [0.120, 0.000, 0.007]}
# The morphing's segments: the joints whose placements one scale factor stretches.
morph_segments:
  pelvis: [right_hip_pitch_joint, left_hip_pitch_joint, waist_yaw_joint]
  # G1's thigh, upper arm and forearm are two placements each (hip yaw and knee, shoulder yaw
  # and elbow, wrist roll and pitch): a segment stretches both.
  thigh: [right_hip_yaw_joint, left_hip_yaw_joint, right_knee_joint, left_knee_joint]
  shank: [right_ankle_pitch_joint, left_ankle_pitch_joint]
  trunk: [right_shoulder_pitch_joint, left_shoulder_pitch_joint]
  upper_arm: [right_shoulder_yaw_joint, left_shoulder_yaw_joint, right_elbow_joint, left_elbow_joint]
  forearm: [right_wrist_roll_joint, left_wrist_roll_joint, right_wrist_pitch_joint, left_wrist_pitch_joint]
