# A 25 N push on the back of the trunk while the robot lifts (the built-in lift played back by
# the servos, from the bent posture at 0.5 s): a contact during motion. The contact-free run the
# thresholds come from is the same lift, untouched.
# exobench contact examples/contact_lift_push.yaml --out runs/contact_lift_push
duration_s: 4.5
motion: lift
lift_start_s: 0.5
probe:
  name: back
  link: WAIST_R_S
  point_in_link_m: [-0.0761, 0.0, 0.22]      # on the back, 22 cm above the waist roll
  direction: [0.994, 0.0, 0.107]              # into the surface, in the link's frame
  direction_in: link
  profile:
    - {time_s: 0.0, force_N: 0.0}
    - {time_s: 1.5, force_N: 0.0}
    - {time_s: 1.6, force_N: 25.0}
    - {time_s: 3.5, force_N: 25.0}
    - {time_s: 3.6, force_N: 0.0}
estimator:
  kind: push
  max_contacts: 3
