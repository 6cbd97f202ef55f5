# Three pushes at once: the back of the trunk (20 N), the front of the left thigh (25 N) and the
# outer right forearm (15 N), arriving 0.3 s apart and held together for 1.4 s. The estimator
# tells up to three contacts apart (`max_contacts`), each on its link's surface with its force.
# exobench contact examples/contact_three_pushes.yaml --out runs/contact_three_pushes
duration_s: 3.8
calibration_s: 1.5
probes:
  - name: trunk
    link: WAIST_R_S
    point_in_link_m: [-0.0761, 0.0, 0.22]      # on the back, 22 cm above the waist roll
    direction: [0.994, 0.0, 0.107]              # into the surface, in the link's frame
    direction_in: link
    profile:
      - {time_s: 0.0, force_N: 0.0}
      - {time_s: 1.0, force_N: 0.0}
      - {time_s: 1.1, force_N: 20.0}
      - {time_s: 3.0, force_N: 20.0}
      - {time_s: 3.1, force_N: 0.0}
  - name: thigh
    link: L_HIP_Y_S
    point_in_link_m: [0.0692, 0.0, -0.15]      # the front of the thigh, 15 cm below the hip
    direction: [-0.972, 0.0, -0.234]
    direction_in: link
    profile:
      - {time_s: 0.0, force_N: 0.0}
      - {time_s: 1.3, force_N: 0.0}
      - {time_s: 1.4, force_N: 25.0}
      - {time_s: 3.0, force_N: 25.0}
      - {time_s: 3.1, force_N: 0.0}
  - name: forearm
    link: R_ELBOW_P_S
    point_in_link_m: [0.0, -0.041, -0.1]       # the outer face of the forearm, 10 cm down
    direction: [0.0, 1.0, 0.0]
    direction_in: link
    profile:
      - {time_s: 0.0, force_N: 0.0}
      - {time_s: 1.6, force_N: 0.0}
      - {time_s: 1.7, force_N: 15.0}
      - {time_s: 3.0, force_N: 15.0}
      - {time_s: 3.1, force_N: 0.0}
estimator:
  kind: push
  max_contacts: 3
