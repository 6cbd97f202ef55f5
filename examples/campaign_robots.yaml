# The same pneumatic lumbar device on three robots, fitted to each (hinges, straps, cuffs and
# muscles from its body: docs/robots.md), one report comparing them: 3 points.
#   exobench campaign examples/campaign_robots.yaml --out runs/campaign_robots
# Talos and G1 need pip install 'exobench[robots]'. Each robot lifts the thesis's 4 kg scaled to
# its mass (JVRC-1 62.4 kg: 4 kg; Talos 90.3 kg: 5.8 kg; G1 33.3 kg: 2.1 kg); G1's fitted
# muscles need 0.4 MPa for the lift's start, the others lift at 0.3 MPa.
name: the pneumatic device on JVRC-1, Talos and G1
base:
  duration_s: 20
  render: false
  conditions:
    - {name: lift, load_kg: 4, target_pressure_MPa: 0.3}
axes:
  - name: robot
    values:
      - {label: jvrc1, set: {robot.name: jvrc1, conditions.0.load_kg: 4.0}}
      - {label: talos, set: {robot.name: talos, conditions.0.load_kg: 5.8}}
      - label: g1
        set: {robot.name: g1, conditions.0.load_kg: 2.1, conditions.0.target_pressure_MPa: 0.4}
