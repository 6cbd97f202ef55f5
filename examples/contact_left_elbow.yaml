# The thesis's first contact case (METHOD.md Chapter 3.5): the standing robot pulled at the left
# elbow, 25 N in a fixed direction (outwards, forwards, a little down), held 1.4 s.
# exobench contact examples/contact_left_elbow.yaml --out runs/contact_left_elbow
duration_s: 3.5
calibration_s: 1.5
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
