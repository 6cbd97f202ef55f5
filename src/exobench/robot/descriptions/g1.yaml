# Unitree G1, 29 DoF (revision 1.0): 1.3 m, 33 kg, the most common research humanoid today. From
# example-robot-data (the robots extra): 6-DoF legs, a 3-DoF waist, 7-DoF arms, no hands. Pitch
# axes are +y, so waist_pitch_joint > 0 bends the trunk forward, as on JVRC-1; the waist bends
# 0.52 rad at most, so the bent postures pitch the pelvis too. Elbow 0 holds the forearm level:
# the arms hang at about 1.5 rad.
name: G1
provider: example-robot-data
urdf: cmeel.prefix/share/example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf
package_dirs: {g1_description: cmeel.prefix/share/example-robot-data/robots/g1_description}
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
standing_joints_rad: {right_shoulder_roll_joint: -0.15, left_shoulder_roll_joint: 0.15, right_elbow_joint: 1.25, left_elbow_joint: 1.25}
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
