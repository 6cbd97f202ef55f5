# The demo's evaluation on Unitree G1 (pip install 'exobench[robots]'): the pneumatic lumbar
# device fitted to G1's body (hinges beside its hips, straps on its back, cuffs on its thighs,
# the muscles sized to its waist's gravity torque). The thesis's 4 kg on the 62.4 kg JVRC-1 is
# 2.1 kg on the 33.3 kg G1; its 6 kg (3.2 kg here) is past what G1's waist (35 N·m) holds bent
# without the device, which the replay needs, so the second condition is 1 kg.
# exobench evaluate examples/evaluate_g1.yaml --out runs/evaluate_g1
robot: {name: g1}
conditions:
  - {name: 1kg, load_kg: 1.0, target_pressure_MPa: 0.4}
  - {name: 2_1kg, load_kg: 2.1, target_pressure_MPa: 0.4}
