# The lift alone with the torque-feedback tracker (thesis Chapter 4): the robot rises as the
# device pushes it and returns to the bend when the device is switched off.
duration_s: 20
controller:
  type: torque-tracking
load_kg_per_wrist: 2.0
device:
  type: pneumatic-lumbar
  schedule:
    events:
      - {time_s: 2.0, active: true}
      - {time_s: 12.0, active: false}
