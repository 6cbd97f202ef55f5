# Where the worn device pushes the robot while it lifts: JVRC-1 plays the built-in lift with
# its servos from 0.5 s, wearing the pneumatic lumbar device switched on at 0.5 s; nothing else
# touches it. As in contact_device_hold.yaml the device's anchors are declared and its forces
# are the estimator's; the links are the search's, the declaration deciding only what the
# residual cannot tell apart (a cuff's push through the hip's yaw axis from one on the hip
# roll's link above: `assign_attachments`, docs/contact.md). The contact-free run is the same
# lift without the device.
# exobench contact examples/contact_device_lift.yaml --out runs/contact_device_lift
duration_s: 6.0
motion: lift
probe: null
declare_device_attachments: true
device:
  type: pneumatic-lumbar
  schedule:
    events:
      - {time_s: 0.5, active: true}
estimator:
  kind: push
  max_contacts: 3
