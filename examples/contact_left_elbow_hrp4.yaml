# The thesis's elbow pull under a real robot's sensing: 1 N·m Coulomb friction on every joint and
# 1 N·m of joint-torque noise. The joints' friction is identified first by the calibration sweep
# (the robot on a stand, as `exobench calibrate`), and each joint's threshold is raised to it.
# exobench contact examples/contact_left_elbow_hrp4.yaml --out runs/contact_left_elbow_hrp4
duration_s: 3.5
calibration_s: 1.5
friction_from_calibration: true
probe:
  name: probe
  link: L_ELBOW_P_S
  point_in_link_m: [-0.0098, 0.0410, -0.1017]   # on the forearm's outer face, 10 cm down
  direction: [0.3, 1.0, -0.2]
  profile:
    - {time_s: 0.0, force_N: 0.0}
    - {time_s: 1.0, force_N: 0.0}
    - {time_s: 1.1, force_N: 25.0}
    - {time_s: 2.5, force_N: 25.0}
    - {time_s: 2.6, force_N: 0.0}
estimator:
  kind: pull
sim:
  joints: {default: {frictionloss_Nm: 1.0}}
  noise: {seed: 1, joint_torque_Nm: 1.0}
