# Two devices against each other over three loads, four sensor-noise seeds each: 24 points.
#   exobench campaign examples/campaign_devices.yaml --out runs/campaign
# Each point is an ordinary evaluation run directory under runs/campaign/points/<id>/; stopped
# at any moment, the same command resumes where it stopped. The seeds are replicates: the
# report gives each device's assist per load and phase as mean ± SD and 95 % intervals over them.
name: pneumatic against passive, 2-6 kg, 4 seeds
base:
  duration_s: 20
  render: false
  conditions:
    - {name: lift, load_kg: 4, target_pressure_MPa: 0.3}
  sim:
    # HRP-4-like torque readings: 1 N·m of noise, drawn anew for each seed.
    noise: {joint_torque_Nm: 1.0, encoder_rad: 0.0001}
axes:
  - name: device
    values:
      # The operator opens the valve at 2 s and closes it at 12 s, as in the demo (a device
      # given without a schedule is never switched on).
      - label: pneumatic
        set:
          device:
            type: pneumatic-lumbar
            schedule: {events: [{time_s: 2, active: true}, {time_s: 12, active: false}]}
          step1: tracker
      # A passive device supports the trunk but does not drive the lift: step 1 plays the
      # motion back at its own timing while the device acts.
      - label: passive
        set: {device: {type: passive-elastic}, step1: playback}
  - name: load_kg
    values:
      # The pneumatic device's regulated pressure rises with the load, as in the demo
      # (a passive device has no pressure: the setting is ignored for it).
      - {label: "2", set: {conditions.0.load_kg: 2, conditions.0.target_pressure_MPa: 0.3}}
      - {label: "4", set: {conditions.0.load_kg: 4, conditions.0.target_pressure_MPa: 0.3}}
      - {label: "6", set: {conditions.0.load_kg: 6, conditions.0.target_pressure_MPa: 0.35}}
  - name: seed
    path: sim.noise.seed
    values: [1, 2, 3, 4]
    replicate: true
