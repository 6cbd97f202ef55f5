# A 20 N push on the back of the trunk, into its surface (a hand, a wall, a device's frame).
# exobench contact examples/contact_trunk_push.yaml --out runs/contact_trunk_push
duration_s: 3.5
calibration_s: 1.5
probe:
  name: probe
  link: WAIST_R_S
  point_in_link_m: [-0.0768, 0.0, 0.2261]        # on the back, 23 cm above the waist roll
  direction: [0.994, 0.0, 0.107]                 # into the surface
  profile:
    - {time_s: 0.0, force_N: 0.0}
    - {time_s: 1.0, force_N: 0.0}
    - {time_s: 1.1, force_N: 20.0}
    - {time_s: 2.5, force_N: 20.0}
    - {time_s: 2.6, force_N: 0.0}
estimator:
  kind: push
