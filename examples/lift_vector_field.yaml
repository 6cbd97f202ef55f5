# The default scenario of `exobench run`: JVRC-1 with 2 kg at each wrist wears the pneumatic
# lumbar device, switched on at 2 s and off at 12 s (the controller does not know when), and
# reproduces the lift-hold-lower sequence with the vector-field tracker (thesis Chapter 5).
duration_s: 20
controller:
  type: vector-field
load_kg_per_wrist: 2.0
device:
  type: pneumatic-lumbar
  target_pressure_MPa: 0.3
  schedule:
    events:
      - {time_s: 2.0, active: true}
      - {time_s: 12.0, active: false}
