# The thesis's second contact case: the right elbow pulled with 30 N whose direction turns about
# the vertical at 20 °/s (from outwards-forwards towards forwards).
# exobench contact examples/contact_right_elbow_moving.yaml --out runs/contact_right_elbow
duration_s: 3.5
calibration_s: 1.5
probe:
  name: probe
  link: R_ELBOW_P_S
  point_in_link_m: [-0.0098, -0.0410, -0.1017]  # on the forearm's outer face, 10 cm down
  direction: [0.3, -1.0, -0.2]
  turn_deg_per_s: 20.0
  profile:
    - {time_s: 0.0, force_N: 0.0}
    - {time_s: 1.0, force_N: 0.0}
    - {time_s: 1.1, force_N: 30.0}
    - {time_s: 2.5, force_N: 30.0}
    - {time_s: 2.6, force_N: 0.0}
estimator:
  kind: pull
