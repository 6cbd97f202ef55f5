# A reduced validation matrix (CI runs it): the 4 kg condition, ideal sensing and HRP-4-like
# sensing (1 N·m torque noise, 1 N·m friction on every joint, 10 % mass and 5 mm centre-of-mass
# errors in the controller's model, 0.2 N·m offsets, 0.05 N·m resolution), two seeds.
#   exobench validate --config examples/validate_ci.yaml --out runs/validate-ci
evaluation:
  conditions:
    - {name: 4kg, load_kg: 4.0}
cases:
  - {name: ideal, rms_error_max_pct: 1.0, peak_error_max_pct: 3.0}
  - name: hrp4-like
    joint_torque_noise_Nm: 1.0
    friction_Nm: 1.0
    mass_error_rel: 0.1
    com_error_m: 0.005
    torque_bias_Nm: 0.2
    torque_quantization_Nm: 0.05
    rms_error_max_pct: 3.0
    peak_error_max_pct: 5.0
seeds: 2
