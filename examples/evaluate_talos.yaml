# The demo's evaluation on Talos (pip install 'exobench[robots]'): the pneumatic lumbar device
# fitted to Talos's body (hinges beside its hips, straps on its back, cuffs on its thighs, the
# muscles sized to its waist's gravity torque), the thesis's loads scaled to its mass
# (4 kg and 6 kg on the 62.4 kg JVRC-1 are 5.8 kg and 8.7 kg on the 90.3 kg Talos).
# exobench evaluate examples/evaluate_talos.yaml --out runs/evaluate_talos
robot: {name: talos}
conditions:
  - {name: 5_8kg, load_kg: 5.8, target_pressure_MPa: 0.3}
  - {name: 8_7kg, load_kg: 8.7, target_pressure_MPa: 0.35}
